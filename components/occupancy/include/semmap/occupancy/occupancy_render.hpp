#pragma once
// The 2D navigation map as people look at it: free white, occupied black, unknown grey, north
// (map +y) up, with the keyframe trajectory in blue.

#include <string>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/pose.hpp"

namespace semmap::occupancy {

// One image pixel per cell, scaled up by an integer factor for small maps (at most max_pixels per
// side). Throws std::invalid_argument for an empty grid, std::runtime_error when the file cannot
// be written.
void write_occupancy_png(const std::string& path, const OccupancyGrid& grid, const Trajectory& trajectory_map,
                         int max_pixels = 4000);

// The estimate against a reference map, per estimate cell: agreeing free white, agreeing occupied
// black, occupied in the reference but free in the estimate red, the other way round blue,
// unknown in the estimate grey. Same scaling and errors as write_occupancy_png.
void write_comparison_png(const std::string& path, const OccupancyGrid& estimate, const OccupancyGrid& reference,
                          int max_pixels = 4000);

}  // namespace semmap::occupancy
