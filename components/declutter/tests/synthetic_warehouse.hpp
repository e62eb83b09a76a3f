#pragma once
// A warehouse-like occupancy grid for the declutter tests: outer walls and rack rows (each rack
// two parallel lines, its faces) along one direction, cross walls along the other, rotated by a
// known angle in the grid, plus random clutter blobs in the aisles; the truth says which
// occupied cell is which.

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/occupancy_grid.hpp"

namespace semmap::declutter::testing {

struct SyntheticWarehouse {
  OccupancyGrid grid;
  std::vector<std::uint8_t> is_clutter;    // per cell
  std::vector<std::uint8_t> is_structure;  // per cell
  std::size_t clutter_cells = 0, structure_cells = 0;
};

// rotation_rad: the warehouse's x axis in the grid frame. 40 x 30 m hall at 0.05 m.
inline SyntheticWarehouse make_warehouse(double rotation_rad, int clutter_blobs, unsigned seed) {
  constexpr double kRes = 0.05, kLength = 40.0, kWidth = 30.0, kWall = 0.15;
  const double c = std::cos(rotation_rad), s = std::sin(rotation_rad);
  // Grid large enough for the rotated hall, with a 1 m margin.
  const double extent_x = std::abs(c) * kLength + std::abs(s) * kWidth + 2.0;
  const double extent_y = std::abs(s) * kLength + std::abs(c) * kWidth + 2.0;
  SyntheticWarehouse w;
  w.grid.resolution_m = kRes;
  w.grid.width = static_cast<int>(std::ceil(extent_x / kRes));
  w.grid.height = static_cast<int>(std::ceil(extent_y / kRes));
  w.grid.origin_x_m = -extent_x / 2;
  w.grid.origin_y_m = -extent_y / 2;
  const std::size_t cells = static_cast<std::size_t>(w.grid.width) * static_cast<std::size_t>(w.grid.height);
  w.grid.cells.assign(cells, OccupancyGrid::kUnknown);
  w.is_clutter.assign(cells, 0);
  w.is_structure.assign(cells, 0);

  // In the hall frame (centre at 0): inside, walls, racks.
  const auto inside = [&](double hx, double hy) { return std::abs(hx) <= kLength / 2 && std::abs(hy) <= kWidth / 2; };
  const auto structure = [&](double hx, double hy) {
    if (!inside(hx, hy)) return false;
    if (std::abs(hx) > kLength / 2 - kWall || std::abs(hy) > kWidth / 2 - kWall) return true;  // outer walls
    if (std::abs(hx) < kWall / 2 && hy > 5.0) return true;                                     // a cross wall
    // Rack rows along x: 8 racks 1.1 m deep, 3.2 m apart (2.1 m aisles), from x = -16 to 14 m.
    if (hx > -16.0 && hx < 14.0 && hy > -12.0 && hy < 12.0) {
      const double row = std::fmod(hy + 12.0, 3.2);
      if (row < kWall || std::abs(row - 1.1) < kWall / 2) return true;  // rack faces
    }
    return false;
  };
  for (int y = 0; y < w.grid.height; ++y) {
    for (int x = 0; x < w.grid.width; ++x) {
      const Eigen::Vector2d p = w.grid.cell_centre_m(x, y);
      const double hx = c * p.x() + s * p.y(), hy = -s * p.x() + c * p.y();
      if (!inside(hx, hy)) continue;
      const std::size_t i = w.grid.index(x, y);
      const bool st = structure(hx, hy);
      w.grid.cells[i] = st ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
      w.is_structure[i] = st;
      w.structure_cells += st;
    }
  }
  // Clutter: irregular blobs (a few overlapping discs, 0.1 - 0.35 m) in free space at least 0.5 m
  // from any structure (checked on a ring of samples around the blob's centre).
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> ux(-kLength / 2 + 1, kLength / 2 - 1), uy(-kWidth / 2 + 1, kWidth / 2 - 1);
  std::uniform_real_distribution<double> radius(0.1, 0.35), jitter(-0.3, 0.3);
  int placed = 0;
  for (int attempt = 0; placed < clutter_blobs && attempt < 100 * clutter_blobs; ++attempt) {
    const double hx = ux(rng), hy = uy(rng);
    bool near_structure = false;
    for (int k = 0; k < 16 && !near_structure; ++k) {
      for (double r : {0.0, 0.4, 0.8}) {
        near_structure = near_structure || structure(hx + r * std::cos(k * M_PI / 8), hy + r * std::sin(k * M_PI / 8));
      }
    }
    if (near_structure) continue;
    ++placed;
    for (int d = 0; d < 3; ++d) {
      const double bx = hx + (d ? jitter(rng) * 0.5 : 0), by = hy + (d ? jitter(rng) * 0.5 : 0), r = radius(rng);
      const double px = c * bx - s * by, py = s * bx + c * by;  // grid frame
      const auto centre = w.grid.cell_at_m({px, py});
      if (!centre) continue;
      const int rc = static_cast<int>(std::ceil(r / kRes));
      for (int dy = -rc; dy <= rc; ++dy) {
        for (int dx = -rc; dx <= rc; ++dx) {
          const int x = centre->x() + dx, y = centre->y() + dy;
          if (!w.grid.contains(x, y) || std::hypot(dx, dy) * kRes > r) continue;
          const std::size_t i = w.grid.index(x, y);
          if (w.is_structure[i] || w.is_clutter[i]) continue;
          w.grid.cells[i] = OccupancyGrid::kOccupied;
          w.is_clutter[i] = 1;
          ++w.clutter_cells;
        }
      }
    }
  }
  return w;
}

}  // namespace semmap::declutter::testing
