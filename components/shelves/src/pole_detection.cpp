#include "semmap/shelves/pole_detection.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>
#include <stdexcept>
#include <unordered_set>

#include "semmap/core/format.hpp"
#include "semmap/shelves/disjoint_sets.hpp"
#include "semmap/shelves/radius_grid.hpp"

namespace semmap::shelves {

std::optional<OptionError> PoleOptions::Validate() const {
  if (auto e = shape.Validate()) return e;
  if (!(h_min_m < h_max_m)) {
    return OptionError{"h_min_m", "must be below h_max_m (got " + format_number(h_min_m) + " and " + format_number(h_max_m) + ")"};
  }
  if (auto e = require_in_range("min_pole_points", min_pole_points, 1, 1000000)) return e;
  if (auto e = require_non_negative("merge_m", merge_m)) return e;
  if (auto e = require_positive("band_cell_m", band_cell_m)) return e;
  if (auto e = require_in_range("floor_tolerance_m", floor_tolerance_m, 0.0, h_min_m)) return e;
  return std::nullopt;
}

PoleDetection detect_poles(const std::vector<Eigen::Vector3f>& points, const PoleOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("pole detection: " + e->field + ": " + e->rule);
  PoleDetection out;
  std::vector<Eigen::Vector3d> candidates;
  candidates.reserve(points.size());
  for (const auto& p : points) candidates.push_back(p.cast<double>());
  out.floor = occupancy::estimate_floor(candidates, occupancy::GroundOptions{});
  if (!out.floor) return out;
  candidates = {};

  std::unordered_set<std::uint64_t> cells, floor_cells;
  const auto add_cell = [&](const Eigen::Vector3f& p, std::unordered_set<std::uint64_t>& seen, std::vector<Eigen::Vector2f>& centres) {
    const auto cx = static_cast<std::int32_t>(std::floor(p.x() / options.band_cell_m));
    const auto cy = static_cast<std::int32_t>(std::floor(p.y() / options.band_cell_m));
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) | static_cast<std::uint32_t>(cy);
    if (seen.insert(key).second) {
      centres.emplace_back(static_cast<float>((cx + 0.5) * options.band_cell_m), static_cast<float>((cy + 0.5) * options.band_cell_m));
    }
  };
  for (const auto& p : points) {
    const double h = out.floor->height_m(p.cast<double>());
    if (std::abs(h) <= options.floor_tolerance_m) add_cell(p, floor_cells, out.floor_cells_m);
    if (!(h > options.h_min_m && h < options.h_max_m)) continue;
    out.band.push_back(p);
    add_cell(p, cells, out.band_cells_m);
  }

  const std::vector<ShapeClass> classes = classify_shapes(out.band, options.shape);
  std::vector<Eigen::Vector3f> pole_points;
  for (std::size_t i = 0; i < out.band.size(); ++i) {
    if (classes[i] == ShapeClass::kPole) pole_points.push_back(out.band[i]);
  }
  out.pole_points = pole_points.size();

  // Clusters at r; the small ones dropped.
  DisjointSets point_sets(pole_points.size());
  {
    const RadiusGrid grid(pole_points, static_cast<float>(options.shape.radius_m));
    std::vector<std::uint32_t> near;
    for (std::size_t i = 0; i < pole_points.size(); ++i) {
      grid.neighbours(pole_points[i], near);
      for (std::uint32_t j : near) point_sets.join(i, j);
    }
  }
  // Each cluster's members; clusters within merge_m of each other in x-y (by their medians) are
  // one pole, placed at the median of all its points: goods beside a pole lend its clusters points
  // on one side, which pull a mean off the pole by up to 0.2 m.
  std::vector<std::vector<std::uint32_t>> members(pole_points.size());
  for (std::size_t i = 0; i < pole_points.size(); ++i) members[point_sets.find(i)].push_back(static_cast<std::uint32_t>(i));
  const auto median_xy = [&](const std::vector<std::uint32_t>& idx) {
    std::vector<double> xs, ys;
    for (std::uint32_t i : idx) {
      xs.push_back(pole_points[i].x());
      ys.push_back(pole_points[i].y());
    }
    const auto mid = static_cast<std::ptrdiff_t>(xs.size() / 2);
    std::nth_element(xs.begin(), xs.begin() + mid, xs.end());
    std::nth_element(ys.begin(), ys.begin() + mid, ys.end());
    return Eigen::Vector2d(xs[static_cast<std::size_t>(mid)], ys[static_cast<std::size_t>(mid)]);
  };
  std::vector<std::vector<std::uint32_t>> kept;
  std::vector<Eigen::Vector2d> kept_xy;
  for (auto& m : members) {
    if (m.size() < static_cast<std::size_t>(options.min_pole_points)) continue;
    kept_xy.push_back(median_xy(m));
    kept.push_back(std::move(m));
  }
  DisjointSets same(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    for (std::size_t j = i + 1; j < kept.size(); ++j) {
      if ((kept_xy[i] - kept_xy[j]).norm() < options.merge_m) same.join(i, j);
    }
  }
  std::vector<std::vector<std::uint32_t>> poles(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    auto& p = poles[same.find(i)];
    p.insert(p.end(), kept[i].begin(), kept[i].end());
  }
  for (const auto& idx : poles) {
    if (idx.empty()) continue;
    Pole pole;
    pole.xy_m = median_xy(idx);
    pole.points = idx.size();
    pole.bottom_m = INFINITY;
    pole.top_m = -INFINITY;
    for (std::uint32_t i : idx) {
      const double h = out.floor->height_m(pole_points[i].cast<double>());
      pole.bottom_m = std::min(pole.bottom_m, h);
      pole.top_m = std::max(pole.top_m, h);
    }
    out.poles.push_back(pole);
  }
  return out;
}

}  // namespace semmap::shelves
