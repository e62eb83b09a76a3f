#include "semmap/registration/correlative_2d.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semmap {
namespace {

// Translation offsets searched, in cells: -steps_xy .. steps_xy on each axis.
int translation_steps(const CorrelativeOptions& o) { return static_cast<int>(std::floor(o.window_xy_m / o.cell_m)); }

// Branch-and-bound depth: the coarsest level's block (2^depth cells) spans the whole window.
int pyramid_depth(const CorrelativeOptions& o) {
  const int span = 2 * translation_steps(o) + 1;
  int depth = 0;
  while ((1 << depth) < span) ++depth;
  return depth;
}

}  // namespace

std::optional<OptionError> CorrelativeOptions::Validate() const {
  if (auto e = require_in_range("cell_m", cell_m, 0.005, 10.0)) return e;
  if (auto e = require_positive("sigma_m", sigma_m)) return e;
  if (auto e = require_in_range("window_xy_m", window_xy_m, 0.0, 50.0)) return e;
  if (auto e = require_in_range("window_yaw_rad", window_yaw_rad, 0.0, M_PI)) return e;
  if (auto e = require_in_range("yaw_step_rad", yaw_step_rad, 1e-4, 1.0)) return e;
  if (auto e = require_non_negative("guess_penalty", guess_penalty)) return e;
  if (auto e = require_positive("penalty_distance_m", penalty_distance_m)) return e;
  if (auto e = require_positive("penalty_yaw_rad", penalty_yaw_rad)) return e;
  if (auto e = require_in_range("free_space_penalty", free_space_penalty, 0.0, 10.0)) return e;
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
  if (options.branch_and_bound) build_pyramid();
}

LikelihoodGrid2D::LikelihoodGrid2D(const PointCloud& map, const std::vector<const PointCloud*>& scans_map,
                                   const CorrelativeOptions& options)
    : LikelihoodGrid2D(map, [&] {
        CorrelativeOptions o = options;
        o.branch_and_bound = false;  // the pyramid is built once the free space is in
        return o;
      }()) {
  options_ = options;
  if (empty()) return;
  if (options_.free_space_penalty > 0) mark_free_space(scans_map);
  if (options_.branch_and_bound) build_pyramid();
}

// Walks every ray from its scan's origin to 3 sigma before its point, cell by cell (Amanatides-Woo),
// and marks cells with no hit nearby (likelihood below 1 %) as free.
void LikelihoodGrid2D::mark_free_space(const std::vector<const PointCloud*>& scans_map) {
  const double cell = options_.cell_m;
  const float free_value = static_cast<float>(-options_.free_space_penalty);
  const double stop_short_m = 3.0 * options_.sigma_m;
  for (const PointCloud* scan_ptr : scans_map) {
    const PointCloud& scan = *scan_ptr;
    const Eigen::Vector2d origin = (scan.sensor_origin.head<2>() - origin_m_) / cell;  // in cells
    for (const auto& p : scan.points) {
      if (!p.allFinite()) continue;
      const Eigen::Vector2d end_m = p.head<2>().cast<double>() - origin_m_;
      const Eigen::Vector2d to_end = end_m / cell - origin;
      const double length = to_end.norm();
      const double usable = length - stop_short_m / cell;
      if (usable <= 0) continue;
      const Eigen::Vector2d direction = to_end / length;
      int x = static_cast<int>(std::floor(origin.x())), y = static_cast<int>(std::floor(origin.y()));
      const int step_x = direction.x() >= 0 ? 1 : -1, step_y = direction.y() >= 0 ? 1 : -1;
      const double inv_x = direction.x() != 0 ? std::abs(1.0 / direction.x()) : INFINITY;
      const double inv_y = direction.y() != 0 ? std::abs(1.0 / direction.y()) : INFINITY;
      double next_x = direction.x() >= 0 ? (x + 1 - origin.x()) * inv_x : (origin.x() - x) * inv_x;
      double next_y = direction.y() >= 0 ? (y + 1 - origin.y()) * inv_y : (origin.y() - y) * inv_y;
      double travelled = 0.0;
      while (travelled < usable) {
        if (x >= 0 && y >= 0 && x < width_ && y < height_) {
          float& value = likelihood_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)];
          if (value < 0.01f) value = free_value;
        }
        if (next_x < next_y) {
          travelled = next_x;
          next_x += inv_x;
          x += step_x;
        } else {
          travelled = next_y;
          next_y += inv_y;
          y += step_y;
        }
      }
    }
  }
}

void LikelihoodGrid2D::build_pyramid() {
  const int depth = pyramid_depth(options_);
  pyramid_pad_ = (1 << depth) - 1;
  const int pad = pyramid_pad_;
  const int w = width_ + pad, h = height_ + pad;
  const auto index = [w](int x, int y) { return static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x); };
  pyramid_.assign(static_cast<std::size_t>(depth) + 1, std::vector<float>());
  std::vector<float>& base = pyramid_[0];
  base.assign(static_cast<std::size_t>(w) * static_cast<std::size_t>(h), 0.0f);
  for (int y = 0; y < height_; ++y) {
    for (int x = 0; x < width_; ++x) {
      base[index(x + pad, y + pad)] = likelihood_[static_cast<std::size_t>(y) * static_cast<std::size_t>(width_) + static_cast<std::size_t>(x)];
    }
  }
  // Level k from level k - 1: the block of 2^k cells is the four blocks of 2^(k-1) it is made of.
  for (int k = 1; k <= depth; ++k) {
    const std::vector<float>& finer = pyramid_[static_cast<std::size_t>(k) - 1];
    std::vector<float>& level = pyramid_[static_cast<std::size_t>(k)];
    level.assign(finer.size(), 0.0f);
    const int half = 1 << (k - 1);
    const auto at = [&](int x, int y) { return x < w && y < h ? finer[index(x, y)] : 0.0f; };
    for (int y = 0; y < h; ++y) {
      for (int x = 0; x < w; ++x) {
        level[index(x, y)] = std::max(std::max(at(x, y), at(x + half, y)), std::max(at(x, y + half), at(x + half, y + half)));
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
    bool found = false;                            // a pose beat the initial value
  };

  // The scan's points in raster cells at one yaw, before the translation offset.
  struct RotatedScan {
    double yaw = 0.0;
    double yaw_cost = 0.0;
    std::vector<int> cx, cy;
  };

  // A pose earlier answers already hold: no pose within separation of it may be the next answer.
  struct Excluded {
    Eigen::Vector2d t = Eigen::Vector2d::Zero();  // m, map frame
    double yaw = 0.0;                              // rad
  };

  struct Problem {
    const LikelihoodGrid2D& map;
    std::vector<RotatedScan> rotations;
    Eigen::Vector2d guess_t;
    double penalty_per_cell2 = 0.0;  // guess penalty per squared cell of offset
    int steps_xy = 0;
    std::size_t scored = 0;
    std::vector<Excluded> excluded;
    double separation_m = 0.0, separation_rad = 0.0;
  };

  static Problem make_problem(const std::vector<Eigen::Vector2d>& points, const LikelihoodGrid2D& map,
                              const Eigen::Vector2d& guess_t, double guess_yaw) {
    const CorrelativeOptions& o = map.options_;
    const double n = static_cast<double>(points.size());
    const double penalty_xy = o.guess_penalty * n / (o.penalty_distance_m * o.penalty_distance_m);
    const double penalty_yaw = o.guess_penalty * n / (o.penalty_yaw_rad * o.penalty_yaw_rad);
    Problem problem{map, {}, guess_t, penalty_xy * o.cell_m * o.cell_m, translation_steps(o), 0, {}, 0.0, 0.0};
    const int steps_yaw = static_cast<int>(std::floor(o.window_yaw_rad / o.yaw_step_rad));
    problem.rotations.reserve(static_cast<std::size_t>(2 * steps_yaw + 1));
    for (int k = -steps_yaw; k <= steps_yaw; ++k) {
      RotatedScan r;
      r.yaw = guess_yaw + k * o.yaw_step_rad;
      const double dyaw = r.yaw - guess_yaw;
      r.yaw_cost = penalty_yaw * dyaw * dyaw;
      const double c = std::cos(r.yaw), s = std::sin(r.yaw);
      r.cx.resize(points.size());
      r.cy.resize(points.size());
      for (std::size_t i = 0; i < points.size(); ++i) {
        const double x = guess_t.x() + c * points[i].x() - s * points[i].y();
        const double y = guess_t.y() + s * points[i].x() + c * points[i].y();
        r.cx[i] = static_cast<int>(std::floor((x - map.origin_m_.x()) / o.cell_m));
        r.cy[i] = static_cast<int>(std::floor((y - map.origin_m_.y()) / o.cell_m));
      }
      problem.rotations.push_back(std::move(r));
    }
    return problem;
  }

  // The summed likelihood of the scan at (dx, dy) cells: exact at level 0; at level k an upper
  // bound of it over the offsets [dx, dx + 2^k) x [dy, dy + 2^k).
  static double sum_at(const Problem& p, const RotatedScan& r, int dx, int dy, int level) {
    const LikelihoodGrid2D& map = p.map;
    double sum = 0.0;
    if (level == 0) {
      const int w = map.width_, h = map.height_;
      for (std::size_t i = 0; i < r.cx.size(); ++i) {
        const int x = r.cx[i] + dx, y = r.cy[i] + dy;
        if (x < 0 || y < 0 || x >= w || y >= h) continue;
        sum += map.likelihood_[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
      }
      return sum;
    }
    const std::vector<float>& grid = map.pyramid_[static_cast<std::size_t>(level)];
    const int pad = map.pyramid_pad_;
    const int w = map.width_ + pad, h = map.height_ + pad;
    for (std::size_t i = 0; i < r.cx.size(); ++i) {
      const int x = r.cx[i] + dx + pad, y = r.cy[i] + dy + pad;
      if (x < 0 || y < 0 || x >= w || y >= h) continue;  // the whole block is outside the raster
      sum += grid[static_cast<std::size_t>(y) * static_cast<std::size_t>(w) + static_cast<std::size_t>(x)];
    }
    return sum;
  }

  // The guess penalty at the offset of [lo, hi] nearest to the guess: its lowest over the block.
  static double min_penalty(const Problem& p, int lo_x, int hi_x, int lo_y, int hi_y) {
    const auto nearest = [](int lo, int hi) { return lo > 0 ? lo : (hi < 0 ? hi : 0); };
    const double ex = nearest(lo_x, hi_x), ey = nearest(lo_y, hi_y);
    return p.penalty_per_cell2 * (ex * ex + ey * ey);
  }

  static bool is_excluded(const Problem& p, const Eigen::Vector2d& t, double yaw) {
    for (const Excluded& e : p.excluded) {
      if ((t - e.t).norm() < p.separation_m && std::abs(yaw - e.yaw) < p.separation_rad) return true;
    }
    return false;
  }

  static void consider(Problem& p, const RotatedScan& r, int dx, int dy, Best& best) {
    const Eigen::Vector2d t = p.guess_t + Eigen::Vector2d(dx, dy) * p.map.options_.cell_m;
    if (!p.excluded.empty() && is_excluded(p, t, r.yaw)) return;
    ++p.scored;
    const double sum = sum_at(p, r, dx, dy, 0);
    const double value = sum - p.penalty_per_cell2 * (static_cast<double>(dx) * dx + static_cast<double>(dy) * dy) - r.yaw_cost;
    if (value > best.value) best = {value, sum, t, r.yaw, true};
  }

  // Every pose of the window.
  static void exhaustive(Problem& p, Best& best) {
    for (const RotatedScan& r : p.rotations) {
      for (int dy = -p.steps_xy; dy <= p.steps_xy; ++dy) {
        for (int dx = -p.steps_xy; dx <= p.steps_xy; ++dx) consider(p, r, dx, dy, best);
      }
    }
  }

  struct Node {
    double bound = 0.0;
    std::size_t rotation = 0;
    int dx = 0, dy = 0;  // the block's lowest offset, cells
    int level = 0;
  };

  static Node bounded(const Problem& p, std::size_t rotation, int dx, int dy, int level) {
    const RotatedScan& r = p.rotations[rotation];
    const int size = 1 << level;
    const int hi_x = std::min(dx + size - 1, p.steps_xy), hi_y = std::min(dy + size - 1, p.steps_xy);
    const double bound = sum_at(p, r, dx, dy, level) - min_penalty(p, dx, hi_x, dy, hi_y) - r.yaw_cost;
    return {bound, rotation, dx, dy, level};
  }

  // Depth first, best bound first; a block whose bound cannot beat the best pose found is dropped.
  static void branch(Problem& p, std::vector<Node>& nodes, Best& best) {
    std::sort(nodes.begin(), nodes.end(), [](const Node& a, const Node& b) { return a.bound > b.bound; });
    for (const Node& node : nodes) {
      if (!(node.bound > best.value)) break;
      if (node.level == 0) {
        consider(p, p.rotations[node.rotation], node.dx, node.dy, best);
        continue;
      }
      const int half = 1 << (node.level - 1);
      std::vector<Node> children;
      children.reserve(4);
      for (int oy : {0, half}) {
        for (int ox : {0, half}) {
          const int dx = node.dx + ox, dy = node.dy + oy;
          if (dx > p.steps_xy || dy > p.steps_xy) continue;  // outside the window
          children.push_back(bounded(p, node.rotation, dx, dy, node.level - 1));
        }
      }
      branch(p, children, best);
    }
  }

  static void branch_and_bound(Problem& p, Best& best) {
    const int depth = static_cast<int>(p.map.pyramid_.size()) - 1;
    std::vector<Node> roots;
    roots.reserve(p.rotations.size());
    for (std::size_t r = 0; r < p.rotations.size(); ++r) roots.push_back(bounded(p, r, -p.steps_xy, -p.steps_xy, depth));
    branch(p, roots, best);
  }

  static std::vector<CorrelativeResult> run(const PointCloud& scan, const LikelihoodGrid2D& map,
                                            const Eigen::Isometry3d& guess, const CorrelativeCandidateOptions& c) {
    std::vector<Eigen::Vector2d> points;
    for (const auto& p : scan.points) {
      if (p.allFinite()) points.emplace_back(p.x(), p.y());
    }
    if (points.empty() || map.empty()) {
      CorrelativeResult none;
      none.T_map_scan = guess;
      return {none};
    }
    const Eigen::Vector2d guess_t = guess.translation().head<2>();
    const double guess_yaw = std::atan2(guess.linear()(1, 0), guess.linear()(0, 0));
    Problem problem = make_problem(points, map, guess_t, guess_yaw);
    problem.separation_m = c.min_separation_m;
    problem.separation_rad = c.min_separation_rad;
    std::vector<CorrelativeResult> results;
    for (int k = 0; k < c.count; ++k) {
      Best best;
      // Later answers are wanted only within max_objective_gap of the first: a bound to prune with.
      if (k > 0) best.value = (results.front().objective - c.max_objective_gap) * static_cast<double>(points.size());
      problem.scored = 0;
      if (map.options_.branch_and_bound) {
        branch_and_bound(problem, best);
      } else {
        exhaustive(problem, best);
      }
      if (!best.found) break;  // no pose left outside the answers so far (within the gap)
      CorrelativeResult result;
      result.found = true;
      result.poses_scored = problem.scored;
      result.score = best.sum / static_cast<double>(points.size());
      result.objective = best.value / static_cast<double>(points.size());
      result.T_map_scan = guess;
      result.T_map_scan.translation().head<2>() = best.t;
      result.T_map_scan.linear() =
          Eigen::AngleAxisd(best.yaw - guess_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * guess.linear();
      results.push_back(result);
      problem.excluded.push_back({best.t, best.yaw});
    }
    return results;
  }
};

double correlative_score_2d(const PointCloud& scan, const LikelihoodGrid2D& map, const Eigen::Isometry3d& T_map_scan) {
  if (map.empty()) return 0.0;
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : scan.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = T_map_scan * p.cast<double>();
    sum += map.at(q.x(), q.y());
    ++n;
  }
  return n > 0 ? sum / static_cast<double>(n) : 0.0;
}

CorrelativeResult correlative_match_2d(const PointCloud& scan, const LikelihoodGrid2D& map,
                                       const Eigen::Isometry3d& guess_T_map_scan) {
  return CorrelativeSearch::run(scan, map, guess_T_map_scan, CorrelativeCandidateOptions{}).front();
}

std::vector<CorrelativeResult> correlative_candidates_2d(const PointCloud& scan, const LikelihoodGrid2D& map,
                                                         const Eigen::Isometry3d& guess_T_map_scan,
                                                         const CorrelativeCandidateOptions& candidates) {
  if (auto e = candidates.Validate()) throw std::invalid_argument("correlative candidates: " + e->field + ": " + e->rule);
  std::vector<CorrelativeResult> results = CorrelativeSearch::run(scan, map, guess_T_map_scan, candidates);
  if (!results.front().found) results.clear();
  return results;
}

std::optional<OptionError> CorrelativeCandidateOptions::Validate() const {
  if (count < 1) return OptionError{"count", "must be at least 1"};
  if (auto e = require_non_negative("min_separation_m", min_separation_m)) return e;
  if (auto e = require_non_negative("min_separation_rad", min_separation_rad)) return e;
  if (!(max_objective_gap >= 0)) return OptionError{"max_objective_gap", "must be >= 0 (or infinity)"};
  return std::nullopt;
}

}  // namespace semmap
