#pragma once
// A 2D occupancy grid in the map frame, laid out as ROS nav_msgs/OccupancyGrid.
//
// Frames: cell (x, y) is column x along the map's x axis and row y along its y axis; row 0 is the
// LOWEST y. The origin is the map-frame pose of the outer (lower-left) corner of cell (0, 0), so
// the centre of cell (x, y) is
//   origin_xy_m + R(origin_yaw_rad) * ((x + 0.5) * resolution_m, (y + 0.5) * resolution_m).
// Images are stored top row first, so image row 0 is grid row height - 1.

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

}  // namespace semmap
