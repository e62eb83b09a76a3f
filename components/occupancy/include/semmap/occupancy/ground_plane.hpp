#pragma once
// The floor as a plane in the map frame, estimated from the data: RANSAC over points well below
// their sensor (the floor is the largest near-horizontal surface there in a warehouse), refined by
// least squares over its inliers. Heights above the floor measure the navigation band.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"

namespace semmap::occupancy {

struct GroundPlane {
  Eigen::Vector3d normal_up = Eigen::Vector3d::UnitZ();  // unit, pointing away from the floor
  double offset_m = 0.0;                                // height(p) = normal_up . p + offset_m
  std::size_t inliers = 0;                              // points that support it (0: given, not estimated)

  double height_m(const Eigen::Vector3d& p_map_m) const { return normal_up.dot(p_map_m) + offset_m; }
  // The map-frame z of the floor below (x, y).
  double floor_z_m(double x_m, double y_m) const {
    return -(normal_up.x() * x_m + normal_up.y() * y_m + offset_m) / normal_up.z();
  }
  // A horizontal floor at map-frame height z_m.
  static GroundPlane horizontal(double z_m) { return {Eigen::Vector3d::UnitZ(), -z_m, 0}; }
};

struct GroundOptions {
  double min_below_sensor_m = 0.4;  // candidates lie at least this far below their sensor origin
  double inlier_distance_m = 0.05;
  double max_tilt_rad = 0.17;       // the floor's normal within 10 deg of the map's z axis
  int iterations = 300;
  std::size_t max_candidates = 50000;  // a random subset of the candidates beyond this many
  std::size_t min_inliers = 200;       // fewer: no floor found
  std::uint32_t seed = 1;              // RANSAC's draws are repeatable

  std::optional<OptionError> Validate() const;
};

// The floor among `candidates_map_m` (map frame; the caller picks points below their sensors), or
// nullopt when no plane within max_tilt_rad of horizontal has min_inliers.
std::optional<GroundPlane> estimate_ground_plane(const std::vector<Eigen::Vector3d>& candidates_map_m,
                                                 const GroundOptions& options);

}  // namespace semmap::occupancy
