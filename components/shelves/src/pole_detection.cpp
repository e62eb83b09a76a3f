#include "semmap/shelves/pole_detection.hpp"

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

  std::unordered_set<std::uint64_t> cells;
  for (const auto& p : points) {
    const double h = out.floor->height_m(p.cast<double>());
    if (!(h > options.h_min_m && h < options.h_max_m)) continue;
    out.band.push_back(p);
    const auto cx = static_cast<std::int32_t>(std::floor(p.x() / options.band_cell_m));
    const auto cy = static_cast<std::int32_t>(std::floor(p.y() / options.band_cell_m));
    const std::uint64_t key = (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) | static_cast<std::uint32_t>(cy);
    if (cells.insert(key).second) {
      out.band_cells_m.emplace_back(static_cast<float>((cx + 0.5) * options.band_cell_m),
                                    static_cast<float>((cy + 0.5) * options.band_cell_m));
    }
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
  std::vector<Pole> clusters(pole_points.size());
  for (auto& c : clusters) {
    c.bottom_m = INFINITY;
    c.top_m = -INFINITY;
  }
  for (std::size_t i = 0; i < pole_points.size(); ++i) {
    Pole& c = clusters[point_sets.find(i)];
    const double h = out.floor->height_m(pole_points[i].cast<double>());
    c.xy_m += pole_points[i].head<2>().cast<double>();
    ++c.points;
    c.bottom_m = std::min(c.bottom_m, h);
    c.top_m = std::max(c.top_m, h);
  }
  std::vector<Pole> kept;
  for (Pole& c : clusters) {
    if (c.points < static_cast<std::size_t>(options.min_pole_points)) continue;
    c.xy_m /= static_cast<double>(c.points);
    kept.push_back(c);
  }

  // Stacked clusters of one pole merged.
  DisjointSets same(kept.size());
  for (std::size_t i = 0; i < kept.size(); ++i) {
    for (std::size_t j = i + 1; j < kept.size(); ++j) {
      if ((kept[i].xy_m - kept[j].xy_m).norm() < options.merge_m) same.join(i, j);
    }
  }
  std::vector<Pole> merged(kept.size());
  for (auto& m : merged) {
    m.bottom_m = INFINITY;
    m.top_m = -INFINITY;
  }
  for (std::size_t i = 0; i < kept.size(); ++i) {
    Pole& m = merged[same.find(i)];
    m.xy_m += kept[i].xy_m * static_cast<double>(kept[i].points);
    m.points += kept[i].points;
    m.bottom_m = std::min(m.bottom_m, kept[i].bottom_m);
    m.top_m = std::max(m.top_m, kept[i].top_m);
  }
  for (Pole& m : merged) {
    if (m.points == 0) continue;
    m.xy_m /= static_cast<double>(m.points);
    out.poles.push_back(m);
  }
  return out;
}

}  // namespace semmap::shelves
