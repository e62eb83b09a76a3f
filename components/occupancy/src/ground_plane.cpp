#include "semmap/occupancy/ground_plane.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

#include "semmap/core/format.hpp"

namespace semmap::occupancy {

std::optional<OptionError> GroundOptions::Validate() const {
  if (auto e = require_non_negative("min_below_sensor_m", min_below_sensor_m)) return e;
  if (auto e = require_positive("inlier_distance_m", inlier_distance_m)) return e;
  if (auto e = require_in_range("max_tilt_rad", max_tilt_rad, 0.0, M_PI / 4)) return e;
  if (auto e = require_in_range("iterations", iterations, 1, 1000000)) return e;
  if (auto e = require_positive("max_candidates", max_candidates)) return e;
  if (auto e = require_positive("min_inliers", min_inliers)) return e;
  if (auto e = require_non_negative("tile_m", tile_m)) return e;
  if (auto e = require_positive("tile_band_m", tile_band_m)) return e;
  if (auto e = require_positive("min_tile_points", min_tile_points)) return e;
  return std::nullopt;
}

std::optional<GroundPlane> estimate_ground_plane(const std::vector<Eigen::Vector3d>& candidates_map_m,
                                                 const GroundOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("ground plane: " + e->field + ": " + e->rule);
  std::mt19937 rng(options.seed);
  std::vector<Eigen::Vector3d> points = candidates_map_m;
  if (points.size() > options.max_candidates) {
    std::shuffle(points.begin(), points.end(), rng);
    points.resize(options.max_candidates);
  }
  if (points.size() < options.min_inliers || points.size() < 3) return std::nullopt;

  const double cos_max_tilt = std::cos(options.max_tilt_rad);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  GroundPlane best;
  for (int it = 0; it < options.iterations; ++it) {
    const Eigen::Vector3d& a = points[pick(rng)];
    const Eigen::Vector3d& b = points[pick(rng)];
    const Eigen::Vector3d& c = points[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (norm < 1e-9) continue;
    n /= norm;
    if (n.z() < 0) n = -n;
    if (n.z() < cos_max_tilt) continue;
    const double offset = -n.dot(a);
    std::size_t inliers = 0;
    for (const auto& p : points) inliers += std::abs(n.dot(p) + offset) < options.inlier_distance_m;
    if (inliers > best.inliers) best = {n, offset, inliers};
  }
  if (best.inliers < options.min_inliers) return std::nullopt;

  // Least squares over the inliers: the plane through their centroid, normal = least eigenvector.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3d*> inliers;
  for (const auto& p : points) {
    if (std::abs(best.height_m(p)) < options.inlier_distance_m) {
      inliers.push_back(&p);
      mean += p;
    }
  }
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto* p : inliers) scatter += (*p - mean) * (*p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d n = solver.eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  if (n.z() < cos_max_tilt) n = best.normal_up;  // a degenerate inlier set: keep the RANSAC plane
  return GroundPlane{n, -n.dot(mean), inliers.size()};
}

double Floor::floor_z_m(double x_m, double y_m) const {
  double z = plane.floor_z_m(x_m, y_m);
  if (tile_m <= 0 || width == 0 || height == 0) return z;
  // Bilinear between tile centres, clamped at the outer centres.
  const double u = std::clamp((x_m - origin_m.x()) / tile_m - 0.5, 0.0, static_cast<double>(width - 1));
  const double v = std::clamp((y_m - origin_m.y()) / tile_m - 0.5, 0.0, static_cast<double>(height - 1));
  const int i = std::min(static_cast<int>(u), width - 2 < 0 ? 0 : width - 2);
  const int j = std::min(static_cast<int>(v), height - 2 < 0 ? 0 : height - 2);
  const int i1 = std::min(i + 1, width - 1), j1 = std::min(j + 1, height - 1);
  const double fu = u - i, fv = v - j;
  const auto at = [&](int a, int b) { return static_cast<double>(correction_m[static_cast<std::size_t>(b) * width + a]); };
  z += (1 - fv) * ((1 - fu) * at(i, j) + fu * at(i1, j)) + fv * ((1 - fu) * at(i, j1) + fu * at(i1, j1));
  return z;
}

std::optional<Floor> estimate_floor(const std::vector<Eigen::Vector3d>& candidates_map_m, const GroundOptions& options,
                                    const ResourceLimits& limits) {
  const auto plane = estimate_ground_plane(candidates_map_m, options);
  if (!plane) return std::nullopt;
  Floor floor = Floor::of_plane(*plane);
  if (options.tile_m <= 0) return floor;
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  for (const auto& p : candidates_map_m) {
    lo = lo.cwiseMin(p.head<2>());
    hi = hi.cwiseMax(p.head<2>());
  }
  floor.tile_m = options.tile_m;
  floor.origin_m = lo;
  // Checked as doubles before any int or allocation: points 141 km apart are not one floor.
  const double tiles_x = std::max(1.0, std::ceil((hi.x() - lo.x()) / options.tile_m));
  const double tiles_y = std::max(1.0, std::ceil((hi.y() - lo.y()) / options.tile_m));
  if (tiles_x * tiles_y > static_cast<double>(limits.max_grid_cells)) {
    throw std::length_error("ground plane: the floor points span " + format_number(hi.x() - lo.x()) + " x " +
                            format_number(hi.y() - lo.y()) + " m: " + format_number(tiles_x) + " x " +
                            format_number(tiles_y) + " tiles of tile_m " + format_number(options.tile_m) +
                            " m, more than the limit max_grid_cells = " + std::to_string(limits.max_grid_cells));
  }
  floor.width = static_cast<int>(tiles_x);
  floor.height = static_cast<int>(tiles_y);
  const std::size_t tiles = static_cast<std::size_t>(floor.width) * static_cast<std::size_t>(floor.height);
  std::vector<std::vector<float>> offsets(tiles);
  for (const auto& p : candidates_map_m) {
    const double dz = p.z() - plane->floor_z_m(p.x(), p.y());
    if (std::abs(dz) > options.tile_band_m) continue;
    const int i = std::min(floor.width - 1, static_cast<int>((p.x() - lo.x()) / options.tile_m));
    const int j = std::min(floor.height - 1, static_cast<int>((p.y() - lo.y()) / options.tile_m));
    offsets[static_cast<std::size_t>(j) * floor.width + i].push_back(static_cast<float>(dz));
  }
  floor.correction_m.assign(tiles, 0.0f);
  std::vector<bool> known(tiles, false);
  std::size_t known_count = 0;
  for (std::size_t t = 0; t < tiles; ++t) {
    auto& o = offsets[t];
    if (o.size() < options.min_tile_points) continue;
    std::nth_element(o.begin(), o.begin() + static_cast<std::ptrdiff_t>(o.size() / 2), o.end());
    floor.correction_m[t] = o[o.size() / 2];
    known[t] = true;
    ++known_count;
  }
  // Tiles without a floor of their own take the mean of known neighbours, ring by ring. Each ring
  // is the unknown tiles next to a known one: linear in the tiles, however far the rings reach.
  const auto for_neighbours = [&](std::size_t t, auto&& visit) {
    const int i = static_cast<int>(t % static_cast<std::size_t>(floor.width));
    const int j = static_cast<int>(t / static_cast<std::size_t>(floor.width));
    for (int dj = -1; dj <= 1; ++dj) {
      for (int di = -1; di <= 1; ++di) {
        const int a = i + di, b = j + dj;
        if ((di == 0 && dj == 0) || a < 0 || b < 0 || a >= floor.width || b >= floor.height) continue;
        visit(static_cast<std::size_t>(b) * floor.width + a);
      }
    }
  };
  std::vector<bool> queued = known;
  std::vector<std::size_t> ring;
  for (std::size_t t = 0; t < tiles && known_count > 0; ++t) {
    if (!known[t]) continue;
    for_neighbours(t, [&](std::size_t u) {
      if (!queued[u]) {
        queued[u] = true;
        ring.push_back(u);
      }
    });
  }
  std::vector<float> values;
  while (!ring.empty()) {
    values.assign(ring.size(), 0.0f);
    for (std::size_t k = 0; k < ring.size(); ++k) {
      double sum = 0;
      int n = 0;
      for_neighbours(ring[k], [&](std::size_t u) {
        if (known[u]) {
          sum += floor.correction_m[u];
          ++n;
        }
      });
      values[k] = static_cast<float>(sum / n);
    }
    for (std::size_t k = 0; k < ring.size(); ++k) {
      floor.correction_m[ring[k]] = values[k];
      known[ring[k]] = true;
    }
    std::vector<std::size_t> next;
    for (std::size_t t : ring) {
      for_neighbours(t, [&](std::size_t u) {
        if (!queued[u]) {
          queued[u] = true;
          next.push_back(u);
        }
      });
    }
    ring = std::move(next);
  }
  return floor;
}

}  // namespace semmap::occupancy
