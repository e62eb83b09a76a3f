#pragma once
// What the fleet map merges: which robots, each robot's frame in the fleet frame, how fleet
// keyframe ids are formed, the merged cloud's voxel (docs/fleet.md, docs/configuration.md).

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "semmap/core/options.hpp"

namespace semmap::fleet {

// The frame a robot's people detections arrive in.
enum class PeopleFrame {
  kRobotMap,  // the robot's pose-graph map frame (what a robot's detector publishes): transformed
  kFleet,     // already in the fleet frame (the simulator publishes its world frame): passed on
};

struct FleetRobotOptions {
  std::string robot_id;
  // The robot's map frame (its first keyframe's pose) in the fleet frame. Unknown: the robot's
  // keyframes are held back until the frame is set at run time (inter-robot alignment).
  std::optional<Eigen::Isometry3d> T_fleet_robotmap;
  PeopleFrame people_frame = PeopleFrame::kRobotMap;
};

struct FleetMapOptions {
  // The robots to merge; a robot's position in this list is its robot index in fleet ids.
  std::vector<FleetRobotOptions> robots;
  // Merge every robot id seen (except the fleet's own), not only the listed ones; an unlisted
  // robot gets the next free index when it first appears.
  bool all_robots = false;
  // The frame of an unlisted robot (all_robots), e.g. identity for robots localised in one site
  // map; unknown: held back until set at run time.
  std::optional<Eigen::Isometry3d> default_T_fleet_robotmap;
  PeopleFrame default_people_frame = PeopleFrame::kRobotMap;
  // Fleet keyframe id = robot index * id_stride + the robot's keyframe id.
  std::uint64_t id_stride = 1'000'000;
  double map_voxel_m = 0.1;  // voxel of the merged map cloud; 0 keeps every point

  std::optional<OptionError> Validate() const;
};

// x, y, z (m) and yaw (rad) about z: the transform a config gives for a robot's frame.
Eigen::Isometry3d planar_frame(double x_m, double y_m, double z_m, double yaw_rad);

}  // namespace semmap::fleet
