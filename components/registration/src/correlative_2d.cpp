#include "semmap/registration/correlative_2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semmap {

std::optional<OptionError> CorrelativeOptions::Validate() const {
  if (auto e = require_in_range("cell_m", cell_m, 0.005, 10.0)) return e;
  if (auto e = require_positive("sigma_m", sigma_m)) return e;
  if (auto e = require_in_range("window_xy_m", window_xy_m, 0.0, 50.0)) return e;
  if (auto e = require_in_range("window_yaw_rad", window_yaw_rad, 0.0, M_PI)) return e;
  if (auto e = require_in_range("yaw_step_rad", yaw_step_rad, 1e-4, 1.0)) return e;
  if (auto e = require_non_negative("guess_penalty", guess_penalty)) return e;
  return std::nullopt;
}

LikelihoodGrid2D::LikelihoodGrid2D(const PointCloud& map, const CorrelativeOptions& options) : options_(options) {
  if (auto e = options.Validate()) throw std::invalid_argument("correlative: " + e->field + ": " + e->rule);
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const auto& p : map.points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.head<2>().cast<double>());
    hi = hi.cwiseMax(p.head<2>().cast<double>());
  }
  if (!lo.allFinite()) return;
  const double margin = 3.0 * options.sigma_m + options.cell_m;
  origin_m_ = lo.array() - margin;
  width_ = static_cast<int>(std::ceil((hi.x() - lo.x() + 2 * margin) / options.cell_m)) + 1;
  height_ = static_cast<int>(std::ceil((hi.y() - lo.y() + 2 * margin) / options.cell_m)) + 1;
  likelihood_.assign(static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_), 0.0f);
  const int reach = static_cast<int>(std::ceil(3.0 * options.sigma_m / options.cell_m));
  const double inv_two_sigma2 = 1.0 / (2.0 * options.sigma_m * options.sigma_m);
  for (const auto& p : map.points) {
    if (!p.allFinite()) continue;
    const int cx = static_cast<int>(std::floor((p.x() - origin_m_.x()) / options.cell_m));
    const int cy = static_cast<int>(std::floor((p.y() - origin_m_.y()) / options.cell_m));
    for (int dy = -reach; dy <= reach; ++dy) {
      for (int dx = -reach; dx <= reach; ++dx) {
        const int x = cx + dx, y = cy + dy;
        if (x < 0 || y < 0 || x >= width_ || y >= height_) continue;
        const double ex = origin_m_.x() + (x + 0.5) * options.cell_m - p.x();
        const double ey = origin_m_.y() + (y + 0.5) * options.cell_m - p.y();
        float& cell = likelihood_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)];
        cell = std::max(cell, static_cast<float>(std::exp(-(ex * ex + ey * ey) * inv_two_sigma2)));
      }
    }
  }
}

double LikelihoodGrid2D::at(double x_m, double y_m) const {
  const int x = static_cast<int>(std::floor((x_m - origin_m_.x()) / options_.cell_m));
  const int y = static_cast<int>(std::floor((y_m - origin_m_.y()) / options_.cell_m));
  if (x < 0 || y < 0 || x >= width_ || y >= height_) return 0.0;
  return likelihood_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)];
}

struct CorrelativeSearch {
  struct Best {
    double value = -INFINITY;
    double sum = 0.0;
    Eigen::Vector2d t = Eigen::Vector2d::Zero();  // m, map frame
    double yaw = 0.0;                              // rad
  };

  // Scores every (yaw, dx, dy) of a grid centred at (t0, yaw0): yaw0 + k yaw_step for |k| <= steps_yaw,
  // t0 + (i, j) * stride cells for |i|, |j| <= steps_xy. The guess penalty is measured from
  // (guess_t, guess_yaw), so both search levels rank poses the same way.
  static void search(const std::vector<Eigen::Vector2d>& points, const LikelihoodGrid2D& map, const Eigen::Vector2d& t0,
                     double yaw0, int steps_xy, int stride, int steps_yaw, double yaw_step, const Eigen::Vector2d& guess_t,
                     double guess_yaw, double penalty_xy, double penalty_yaw, Best& best) {
    const CorrelativeOptions& o = map.options_;
    const int w = map.width_, h = map.height_;
    std::vector<int> cx(points.size()), cy(points.size());
    for (int k = -steps_yaw; k <= steps_yaw; ++k) {
      const double yaw = yaw0 + k * yaw_step;
      const double c = std::cos(yaw), s = std::sin(yaw);
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double x = t0.x() + c * points[i].x() - s * points[i].y();
        const double y = t0.y() + s * points[i].x() + c * points[i].y();
        cx[i] = static_cast<int>(std::floor((x - map.origin_m_.x()) / o.cell_m));
        cy[i] = static_cast<int>(std::floor((y - map.origin_m_.y()) / o.cell_m));
      }
      const double dyaw = yaw - guess_yaw;
      const double yaw_cost = penalty_yaw * dyaw * dyaw;
      for (int dy = -steps_xy; dy <= steps_xy; ++dy) {
        for (int dx = -steps_xy; dx <= steps_xy; ++dx) {
          double sum = 0.0;
          for (std::size_t i = 0; i < points.size(); ++i) {
            const int x = cx[i] + dx * stride, y = cy[i] + dy * stride;
            if (x < 0 || y < 0 || x >= w || y >= h) continue;
            sum += map.likelihood_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
          }
          const Eigen::Vector2d t = t0 + Eigen::Vector2d(dx, dy) * (stride * o.cell_m);
          const double value = sum - penalty_xy * (t - guess_t).squaredNorm() - yaw_cost;
          if (value > best.value) best = {value, sum, t, yaw};
        }
      }
    }
  }

  static CorrelativeResult run(const PointCloud& scan, const LikelihoodGrid2D& map, const Eigen::Isometry3d& guess) {
    CorrelativeResult result;
    result.T_map_scan = guess;
    std::vector<Eigen::Vector2d> points;
    for (const auto& p : scan.points) {
      if (p.allFinite()) points.emplace_back(p.x(), p.y());
    }
    if (points.empty() || map.empty()) return result;
    const CorrelativeOptions& o = map.options_;
    const Eigen::Vector2d guess_t = guess.translation().head<2>();
    const double guess_yaw = std::atan2(guess.linear()(1, 0), guess.linear()(0, 0));
    const double n = static_cast<double>(points.size());
    const double penalty_xy = o.window_xy_m > 0 ? o.guess_penalty * n / (o.window_xy_m * o.window_xy_m) : 0.0;
    const double penalty_yaw = o.window_yaw_rad > 0 ? o.guess_penalty * n / (o.window_yaw_rad * o.window_yaw_rad) : 0.0;
    // One level: every cell and yaw step of the window. (A coarse-to-fine search over every
    // second cell was measured to lose the true peak on intel and derail the odometry.)
    Best fine;
    search(points, map, guess_t, guess_yaw, static_cast<int>(std::floor(o.window_xy_m / o.cell_m)), 1,
           static_cast<int>(std::floor(o.window_yaw_rad / o.yaw_step_rad)), o.yaw_step_rad, guess_t, guess_yaw, penalty_xy,
           penalty_yaw, fine);
    result.found = true;
    result.score = fine.sum / n;
    result.T_map_scan = guess;
    result.T_map_scan.translation().head<2>() = fine.t;
    result.T_map_scan.linear() =
        Eigen::AngleAxisd(fine.yaw - guess_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * guess.linear();
    return result;
  }
};

CorrelativeResult correlative_match_2d(const PointCloud& scan, const LikelihoodGrid2D& map,
                                       const Eigen::Isometry3d& guess_T_map_scan) {
  return CorrelativeSearch::run(scan, map, guess_T_map_scan);
}

}  // namespace semmap
