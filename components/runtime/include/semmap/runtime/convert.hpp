#pragma once
// Domain types <-> IDL types for the types every component shares. Nodes with types of their own
// keep a convert.hpp of their own beside their node.

#include <string>
#include <vector>

#include <semmap/msg/Common.h>
#include <semmap/msg/Keyframe.h>
#include <semmap/msg/OccupancyGrid.h>
#include <semmap/msg/Odometry.h>
#include <semmap/msg/PickSlots.h>
#include <semmap/msg/PointCloud.h>
#include <semmap/msg/Trajectory.h>

#include "semmap/core/keyframe.hpp"
#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"

namespace semmap::runtime {

msg::Pose3 to_msg(const Eigen::Isometry3d& T);
Eigen::Isometry3d from_msg(const msg::Pose3& pose);

msg::Covariance6 to_msg(const Covariance6& covariance);
Covariance6 from_msg(const msg::Covariance6& covariance);

// Fills `out` in place so that a reused message keeps its sequences' capacity.
void to_msg(const PointCloud& cloud, const std::string& robot_id, msg::PointCloud& out);
PointCloud from_msg(const msg::PointCloud& cloud);

msg::Trajectory to_msg(const Trajectory& trajectory, const std::string& robot_id, const std::string& frame_id,
                       std::int64_t stamp_ns);
Trajectory from_msg(const msg::Trajectory& trajectory);

// A pose estimate T_frame_child at one instant (wheel or lidar odometry).
msg::Odometry to_odometry_msg(const std::string& robot_id, std::int64_t stamp_ns, const std::string& frame_id,
                              const std::string& child_frame_id, const Eigen::Isometry3d& T_frame_child,
                              const Covariance6& covariance);

// header.frame_id is "odom": the keyframe's pose is the odometry's T_odom_sensor.
void to_msg(const Keyframe& keyframe, const std::string& robot_id, msg::Keyframe& out);
Keyframe from_msg(const msg::Keyframe& keyframe);

// Cells -1 (unknown) travel as 255. Fills `out` in place (the cells keep their capacity).
void to_msg(const OccupancyGrid& grid, const std::string& robot_id, std::int64_t stamp_ns, msg::OccupancyGrid& out);
// Throws std::invalid_argument when the message is inconsistent (cell count, a value above 100
// that is not 255, a bad resolution): a peer's bug must not become a silently wrong map.
OccupancyGrid from_msg(const msg::OccupancyGrid& grid);

// Fills the slots and the header of `out` (frame "map"); version, site and racks are the
// publisher's. PickSlot::bay does not travel (the JSON file has no bay either).
void to_msg(const std::vector<PickSlot>& slots, const std::string& robot_id, std::int64_t stamp_ns, msg::PickSlots& out);
// Throws std::invalid_argument when a slot could not be written to the pick-slot JSON (a
// non-finite number, an extent that is not > 0, a duplicate id) or the frame is not "map".
std::vector<PickSlot> from_msg(const msg::PickSlots& slots);

}  // namespace semmap::runtime
