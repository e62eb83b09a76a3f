#pragma once
// A 2D occupancy grid in the map frame, laid out as ROS nav_msgs/OccupancyGrid.
//
// Frames: cell (x, y) is column x along the map's x axis and row y along its y axis; row 0 is the
// LOWEST y. The origin is the map-frame pose of the outer (lower-left) corner of cell (0, 0), so
// the centre of cell (x, y) is
//   origin_xy_m + R(origin_yaw_rad) * ((x + 0.5) * resolution_m, (y + 0.5) * resolution_m).
// Images are stored top row first, so image row 0 is grid row height - 1.

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"

namespace semmap {

struct OccupancyGrid {
  // Cell values: occupancy probability in percent, or unknown.
  static constexpr std::int8_t kUnknown = -1;
  static constexpr std::int8_t kFree = 0;
  static constexpr std::int8_t kOccupied = 100;

  int width = 0;                // cells along map x
  int height = 0;               // cells along map y
  double resolution_m = 0.05;   // edge length of one (square) cell
  double origin_x_m = 0;        // map-frame pose of the lower-left corner of cell (0, 0)
  double origin_y_m = 0;
  double origin_yaw_rad = 0;
  std::vector<std::int8_t> cells;  // width * height, row-major, row 0 = lowest y

  bool contains(int x, int y) const { return x >= 0 && y >= 0 && x < width && y < height; }

  // Row-major index of cell (x, y); the cell must be inside the grid (see contains()).
  std::size_t index(int x, int y) const {
    return static_cast<std::size_t>(y) * static_cast<std::size_t>(width) + static_cast<std::size_t>(x);
  }

  std::int8_t at(int x, int y) const { return cells[index(x, y)]; }
  std::int8_t& at(int x, int y) { return cells[index(x, y)]; }

  // Centre of cell (x, y) in the map frame, m. Defined for any x, y (also outside the grid).
  Eigen::Vector2d cell_centre_m(int x, int y) const {
    const double gx_m = (x + 0.5) * resolution_m;
    const double gy_m = (y + 0.5) * resolution_m;
    const double c = std::cos(origin_yaw_rad), s = std::sin(origin_yaw_rad);
    return {origin_x_m + c * gx_m - s * gy_m, origin_y_m + s * gx_m + c * gy_m};
  }

  // The cell holding map-frame point p_map_m (cells are half-open: [x, x + 1) * resolution),
  // or nullopt when the point is outside the grid.
  std::optional<Eigen::Vector2i> cell_at_m(const Eigen::Vector2d& p_map_m) const {
    const double dx_m = p_map_m.x() - origin_x_m, dy_m = p_map_m.y() - origin_y_m;
    const double c = std::cos(origin_yaw_rad), s = std::sin(origin_yaw_rad);
    // Rotate into the grid frame, then to cell units; compare as doubles so that far-away
    // points cannot overflow an int.
    const double gx = std::floor((c * dx_m + s * dy_m) / resolution_m);
    const double gy = std::floor((-s * dx_m + c * dy_m) / resolution_m);
    if (!(gx >= 0 && gy >= 0 && gx < width && gy < height)) return std::nullopt;
    return Eigen::Vector2i(static_cast<int>(gx), static_cast<int>(gy));
  }

  // The first inconsistency (field, rule), or nullopt: sizes >= 0, resolution finite and > 0,
  // origin finite, width * height cells, every cell -1 or in [0, 100].
  std::optional<OptionError> Validate() const {
    if (width < 0) return OptionError{"width", "must be >= 0 (got " + std::to_string(width) + ")"};
    if (height < 0) return OptionError{"height", "must be >= 0 (got " + std::to_string(height) + ")"};
    if (!std::isfinite(resolution_m) || resolution_m <= 0) {
      return OptionError{"resolution_m", "must be finite and > 0 (got " + std::to_string(resolution_m) + ")"};
    }
    if (!std::isfinite(origin_x_m) || !std::isfinite(origin_y_m) || !std::isfinite(origin_yaw_rad)) {
      return OptionError{"origin", "must be finite"};
    }
    const std::size_t expected = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
    if (cells.size() != expected) {
      return OptionError{"cells", "must hold width * height = " + std::to_string(expected) + " values (got " +
                                      std::to_string(cells.size()) + ")"};
    }
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (cells[i] < kUnknown || cells[i] > kOccupied) {
        return OptionError{"cells", "must be -1 or in [0, 100] (cell " + std::to_string(i) + " is " +
                                        std::to_string(cells[i]) + ")"};
      }
    }
    return std::nullopt;
  }
};

// The part of `grid` that holds every known cell, plus margin_cells of unknown around it (within
// the grid), with the origin moved to match; the grid itself when nothing is known.
inline OccupancyGrid cropped_to_known(const OccupancyGrid& grid, int margin_cells = 10) {
  int x0 = grid.width, y0 = grid.height, x1 = -1, y1 = -1;
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      if (grid.at(x, y) == OccupancyGrid::kUnknown) continue;
      x0 = std::min(x0, x);
      y0 = std::min(y0, y);
      x1 = std::max(x1, x);
      y1 = std::max(y1, y);
    }
  }
  if (x1 < 0) return grid;
  x0 = std::max(0, x0 - margin_cells);
  y0 = std::max(0, y0 - margin_cells);
  x1 = std::min(grid.width - 1, x1 + margin_cells);
  y1 = std::min(grid.height - 1, y1 + margin_cells);
  OccupancyGrid out = grid;
  out.width = x1 - x0 + 1;
  out.height = y1 - y0 + 1;
  const double c = std::cos(grid.origin_yaw_rad), s = std::sin(grid.origin_yaw_rad);
  out.origin_x_m = grid.origin_x_m + (c * x0 - s * y0) * grid.resolution_m;
  out.origin_y_m = grid.origin_y_m + (s * x0 + c * y0) * grid.resolution_m;
  out.cells.assign(static_cast<std::size_t>(out.width) * static_cast<std::size_t>(out.height), OccupancyGrid::kUnknown);
  for (int y = 0; y < out.height; ++y) {
    for (int x = 0; x < out.width; ++x) out.at(x, y) = grid.at(x + x0, y + y0);
  }
  return out;
}

}  // namespace semmap
