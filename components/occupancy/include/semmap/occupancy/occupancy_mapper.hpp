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
#include <vector>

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
  // Checked in update() before anything changes. false: update() throws MapTooLarge (a map missing
  // a keyframe would be a silent wrong result offline). true: a keyframe that would take the map
  // past max_grid_cells is dropped and listed in OccupancyUpdate::rejected, the map unchanged by
  // it (a live node goes on with the next keyframes).
  bool drop_keyframes_over_limit = false;

  std::optional<OptionError> Validate() const;
};

// A keyframe update() dropped (drop_keyframes_over_limit), and why.
struct RejectedKeyframe {
  std::int64_t stamp_ns = 0;
  std::string reason;  // the extent it would need, its cells and the limit
};

// What one update did (outcomes as data).
struct OccupancyUpdate {
  bool rebuilt = false;
  std::string reason;                 // why it rebuilt ("first keyframes", "loop closure moved ...")
  std::size_t keyframes_inserted = 0;
  ScanInsertStats rays;               // summed over the keyframes inserted
  std::vector<RejectedKeyframe> rejected;  // dropped before anything changed, in stamp order
  double time_ms = 0.0;
};

class OccupancyMapper {
 public:
  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit OccupancyMapper(const OccupancyOptions& options);

  // Stores a keyframe; it is raytraced at the next update(). A keyframe whose stamp is already held
  // is kept beside the other (real logs repeat stamps: csail's 406 scans carry two). Throws
  // std::invalid_argument for a pose or sensor origin that is not finite.
  void add_keyframe(std::int64_t stamp_ns, PointCloud cloud_sensor, const Eigen::Isometry3d& T_map_sensor);
  // New map-frame poses of held keyframes, matched by stamp (others are ignored); poses that
  // share a stamp go to the keyframes of that stamp in the order they were added. Returns how many
  // matched.
  std::size_t set_poses(const Trajectory& poses_map);

  // Raytraces what is new, or rebuilds when a keyframe moved beyond the tolerance or saw beyond the
  // grid. The x-y extent is checked against limits.max_grid_cells first, before the map or the
  // held keyframes change: MapTooLarge naming the extent of all keyframes, or with
  // drop_keyframes_over_limit the keyframes already mapped are taken first, then the new ones in
  // stamp order, and each that would take the grid past the limit is dropped. Throws MapTooLarge
  // when the voxel map would exceed max_memory_mb (the old map then stays).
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
    Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();
    std::optional<Eigen::Isometry3d> T_map_sensor_traced;  // where it was raytraced, if it was
    // reach()'s x-y, kept with the pose it was computed at: admission checks every keyframe at
    // every update, which must not cost a pass over every point.
    std::optional<Eigen::Isometry3d> T_map_sensor_reached;
    Eigen::Vector2d reach_min_m = Eigen::Vector2d::Zero();
    Eigen::Vector2d reach_max_m = Eigen::Vector2d::Zero();
  };
  Bounds3 reach(const Held& keyframe) const;  // x-y area its rays can reach, z from the floor
  void update_reach_xy(Held& keyframe) const;
  bool inside_grid(const Bounds3& b) const;
  // Drops (or refuses) the keyframes that would take the grid past max_grid_cells; true when one
  // that was already raytraced was dropped, so the map must be rebuilt without it.
  bool admit_keyframes(OccupancyUpdate& update);
  void rebuild(OccupancyUpdate& update, double extra_margin_m);

  OccupancyOptions options_;
  // By stamp, then by the order of arrival (a repeated stamp is a second keyframe, not a replacement).
  struct KeyframeKey {
    std::int64_t stamp_ns = 0;
    std::uint64_t arrival = 0;
    bool operator<(const KeyframeKey& o) const { return stamp_ns != o.stamp_ns ? stamp_ns < o.stamp_ns : arrival < o.arrival; }
  };
  std::map<KeyframeKey, Held> keyframes_;
  std::uint64_t arrivals_ = 0;
  std::unique_ptr<VoxelOccupancyMap> map_;
  std::optional<Floor> ground_;
  bool planar_ = false;
  std::size_t rebuilds_ = 0;
};

}  // namespace semmap::occupancy
