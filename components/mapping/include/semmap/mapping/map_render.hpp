#pragma once
// A picture of a map from above: map points darker where more of them stack up (the floor of a 3D
// map is left out: points within floor_clearance_m of the 2nd-percentile height), the trajectory
// in blue, keyframes as dots and accepted loop closures in red.

#include <string>
#include <vector>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"

namespace semmap::mapping {

struct MapRenderOptions {
  double pixels_per_m = 20.0;
  double margin_m = 2.0;
  double floor_clearance_m = 0.3;
  int max_pixels = 8000;  // per side; pixels_per_m is lowered to fit
};

struct LoopLine {
  Eigen::Vector3d a = Eigen::Vector3d::Zero();
  Eigen::Vector3d b = Eigen::Vector3d::Zero();
};

// Writes a PNG. Throws std::runtime_error when the file cannot be written, std::invalid_argument
// when there is nothing to draw.
void write_map_png(const std::string& path, const PointCloud& map, const Trajectory& trajectory,
                   const Trajectory& keyframes, const std::vector<LoopLine>& loop_closures,
                   const MapRenderOptions& options = {});

}  // namespace semmap::mapping
