#pragma once
// Keyframes (clouds in their sensor frame, poses in the map frame) to the voxel map and the 2D
// navigation map, following the pose graph: when a loop closure moves keyframes, the voxel map is
// rebuilt from every keyframe at its new pose, so the map never keeps the walls of the
// pre-closure estimate; otherwise new keyframes are raytraced into the map as they come.
// What `semmap occupancy` runs once, and what the occupancy component runs as keyframes arrive.

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>

#include "semmap/core/resource_limits.hpp"
#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/occupancy/band_projection.hpp"
#include "semmap/occupancy/ground_plane.hpp"
#include "semmap/occupancy/voxel_occupancy.hpp"

namespace semmap::occupancy {

struct OccupancyOptions {
  double resolution_m = 0.1;  // voxel and 2D cell edge
  SensorModelOptions model;
  BandProjectionOptions band;
  GroundOptions ground;
  // Given: the floor is level, this far below the first keyframe's sensor; otherwise estimated.
  std::optional<double> sensor_height_m;
  // The 3D grid reaches this far above the floor; rays above are cut there (they still clear the
  // band on their way up). A metre over the band: the 3D map is for navigation, map.pcd shows the rest.
  double max_height_m = 3.0;
  double margin_m = 1.0;       // around the area the keyframes' rays reach
  double grow_margin_m = 10.0; // a grid rebuilt because a keyframe saw beyond it grows this much more
  double max_memory_mb = 4096; // a larger voxel map is refused, with the size it would need
  // A keyframe that moved more than this since it was raytraced makes the map rebuild.
  double rebuild_translation_m = 0.02;
  double rebuild_rotation_rad = 0.0035;  // 0.2 deg
  // The largest 2D grid (cells in x-y: the voxel map's columns, the floor's tiles): keyframes far
  // apart are refused with the extent rather than a bad_alloc. Set by the caller (config limits).
  ResourceLimits limits;

  std::optional<OptionError> Validate() const;
};

// What one update did (outcomes as data).
struct OccupancyUpdate {
  bool rebuilt = false;
  std::string reason;                 // why it rebuilt ("first keyframes", "loop closure moved ...")
  std::size_t keyframes_inserted = 0;
  ScanInsertStats rays;               // summed over the keyframes inserted
  double time_ms = 0.0;
};

class OccupancyMapper {
 public:
  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit OccupancyMapper(const OccupancyOptions& options);

  // Stores a keyframe; it is raytraced at the next update(). A keyframe with a stamp already held
  // replaces it. Throws std::invalid_argument for a pose or sensor origin that is not finite.
  void add_keyframe(std::int64_t stamp_ns, PointCloud cloud_sensor, const Eigen::Isometry3d& T_map_sensor);
  // New map-frame poses of held keyframes, matched by stamp (others are ignored); returns how
  // many matched.
  std::size_t set_poses(const Trajectory& poses_map);

  // Raytraces what is new, or rebuilds when a keyframe moved beyond the tolerance or saw beyond the
  // grid. Throws MapTooLarge when the grid the keyframes need exceeds max_memory_mb.
  OccupancyUpdate update();

  // The 2D map of the band (empty grid before the first update with keyframes).
  OccupancyGrid grid() const;
  const VoxelOccupancyMap* voxels() const { return map_.get(); }
  const std::optional<Floor>& ground() const { return ground_; }
  bool planar() const { return planar_; }
  // Height of the first keyframe's sensor above the floor (nullopt for planar data).
  std::optional<double> sensor_height_m() const;
  std::size_t keyframes() const { return keyframes_.size(); }
  std::size_t rebuilds() const { return rebuilds_; }
  Trajectory keyframe_poses() const;

 private:
  struct Held {
    PointCloud cloud;
    Eigen::Isometry3d T_map_sensor;
    std::optional<Eigen::Isometry3d> T_map_sensor_traced;  // where it was raytraced, if it was
  };
  Bounds3 reach(const Held& keyframe) const;  // x-y area its rays can reach, z from the floor
  bool inside_grid(const Bounds3& b) const;
  void rebuild(OccupancyUpdate& update, double extra_margin_m);

  OccupancyOptions options_;
  std::map<std::int64_t, Held> keyframes_;  // by stamp
  std::unique_ptr<VoxelOccupancyMap> map_;
  std::optional<Floor> ground_;
  bool planar_ = false;
  std::size_t rebuilds_ = 0;
};

}  // namespace semmap::occupancy
