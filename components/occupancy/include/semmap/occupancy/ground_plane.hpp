#pragma once
// The floor in the map frame, estimated from the data: a plane by RANSAC over points well below
// their sensor (the floor is the largest near-horizontal surface there in a warehouse), refined by
// least squares over its inliers; then a height correction per tile, so that a floor that bends
// (a ramp, or a map whose odometry drifted a few centimetres in height) is followed. Heights above
// the floor measure the navigation band.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"
#include "semmap/core/resource_limits.hpp"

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
  double tile_m = 5.0;                 // edge of a floor-correction tile (0: the plane alone)
  double tile_band_m = 0.25;           // points this close to the plane count for their tile
  std::size_t min_tile_points = 30;    // fewer: the tile takes its neighbours' correction
  std::uint32_t seed = 1;              // RANSAC's draws are repeatable

  std::optional<OptionError> Validate() const;
};

// The plane plus per-tile corrections, bilinear between tile centres.
struct Floor {
  GroundPlane plane;
  double tile_m = 0.0;                     // 0: no tiles
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // corner of tile (0, 0)
  int width = 0, height = 0;               // tiles
  std::vector<float> correction_m;         // per tile, along z, row-major

  double floor_z_m(double x_m, double y_m) const;
  double height_m(const Eigen::Vector3d& p_map_m) const {
    return (p_map_m.z() - floor_z_m(p_map_m.x(), p_map_m.y())) * plane.normal_up.z();
  }
  static Floor of_plane(const GroundPlane& plane) { return Floor{plane, 0.0, Eigen::Vector2d::Zero(), 0, 0, {}}; }
};

// The floor among `candidates_map_m` (map frame; the caller picks points below their sensors), or
// nullopt when no plane within max_tilt_rad of horizontal has min_inliers.
std::optional<GroundPlane> estimate_ground_plane(const std::vector<Eigen::Vector3d>& candidates_map_m,
                                                 const GroundOptions& options);

// The plane, then the tile corrections from the same candidates (the median offset of the points
// within tile_band_m of the plane, per tile; tiles without enough take their neighbours').
// Throws std::length_error naming the extent when the tiles would be more than
// limits.max_grid_cells.
std::optional<Floor> estimate_floor(const std::vector<Eigen::Vector3d>& candidates_map_m, const GroundOptions& options,
                                    const ResourceLimits& limits = default_resource_limits());

}  // namespace semmap::occupancy
