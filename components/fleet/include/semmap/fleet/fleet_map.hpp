#pragma once
// The fleet map: the keyframes and pose graphs of several robots in one frame. Each robot's
// keyframes get fleet-unique ids (FleetIdScheme) and fleet-unique stamps (the robot's stamp, moved
// on by 1 ns while another robot's keyframe holds it: the consumers of the fleet instance, such as
// occupancy, match keyframes and poses by stamp, and simulated robots share a clock). A robot's
// pose graph republishing moves its keyframes; the fleet poses are every robot's latest graph
// poses mapped by its T_fleet_robotmap. A robot whose frame is not known yet has its keyframes
// held back; setting its frame (an alignment, at run time) releases them.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/keyframe.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/fleet/fleet_ids.hpp"
#include "semmap/fleet/fleet_options.hpp"
#include "semmap/fleet/frame_table.hpp"

namespace semmap::fleet {

// A robot's state as the status heartbeat reports it.
struct FleetRobotStatus {
  std::string robot_id;
  bool listed = false;
  bool seen = false;          // any sample of it arrived
  bool frame_known = false;
  std::size_t keyframes = 0;  // in the fleet map
  std::size_t held = 0;       // waiting for the robot's frame
  std::size_t posed = 0;      // with a pose from the robot's pose graph
  std::size_t people_dropped = 0;  // detections that came while its frame was unknown
};

class FleetMap {
 public:
  // Throws std::invalid_argument when options.Validate() fails.
  explicit FleetMap(const FleetMapOptions& options);

  bool accepts(const std::string& robot_id) const { return frames_.accepts(robot_id); }

  // A robot's keyframe (its own id, stamp, T_odom_sensor). Returns the fleet keyframes now in the
  // fleet frame: this one, or none while the robot's frame is unknown. A keyframe of a robot the
  // fleet does not take is ignored. Throws std::out_of_range when its id does not fit the scheme.
  std::vector<Keyframe> add_keyframe(const std::string& robot_id, Keyframe keyframe);
  // A robot's pose graph republished (T_robotmap_sensor by the robot's stamps). Returns whether
  // the fleet poses changed.
  bool set_poses(const std::string& robot_id, const Trajectory& poses_robotmap);
  // The robot's frame became known or changed (alignment). Returns the keyframes released.
  // Throws std::invalid_argument as FrameTable::set_frame.
  std::vector<Keyframe> set_frame(const std::string& robot_id, const Eigen::Isometry3d& T_fleet_robotmap);

  // People detections (x, y on the floor) of a robot in the fleet frame; nullopt when the fleet
  // does not take the robot or its frame is not known yet (then they are counted as dropped).
  std::optional<std::vector<Eigen::Vector2d>> people_in_fleet(const std::string& robot_id,
                                                              const std::vector<Eigen::Vector2d>& detections);

  // Every keyframe in the fleet frame with a pose from its robot's graph: (fleet stamp,
  // T_fleet_sensor), by stamp.
  Trajectory poses() const;
  // The keyframes' clouds at their fleet poses (graph pose, else odometry), frame "map" (the fleet
  // frame), voxel-filtered at map_voxel_m.
  PointCloud map_cloud() const;
  std::size_t keyframes() const;  // in the fleet frame
  std::vector<FleetRobotStatus> status() const;
  const FleetIdScheme& ids() const { return ids_; }

 private:
  struct Held {
    Keyframe keyframe;  // the robot's cloud and odometry pose; id and stamp the fleet's
    std::optional<Eigen::Isometry3d> T_robotmap_sensor;  // from the robot's pose graph
  };
  struct RobotState {
    std::map<std::int64_t, Held> by_robot_stamp;
    std::map<std::int64_t, Eigen::Isometry3d> latest_poses;  // the graph's, by the robot's stamp
    bool seen = false;
    std::size_t people_dropped = 0;
  };

  Keyframe in_fleet_frame(const RobotEntry& robot, const Held& held) const;
  std::int64_t unique_stamp(std::int64_t robot_stamp_ns);

  FleetMapOptions options_;
  FrameTable frames_;
  FleetIdScheme ids_;
  std::map<std::string, RobotState> robots_;
  std::set<std::int64_t> stamps_in_use_;
};

}  // namespace semmap::fleet
