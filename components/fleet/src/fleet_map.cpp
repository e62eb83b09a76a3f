#include "semmap/fleet/fleet_map.hpp"

#include <algorithm>

#include "semmap/core/cloud_filters.hpp"

namespace semmap::fleet {

FleetMap::FleetMap(const FleetMapOptions& options) : options_(options), frames_(options), ids_(options.id_stride) {}

std::int64_t FleetMap::unique_stamp(std::int64_t robot_stamp_ns) {
  std::int64_t stamp = robot_stamp_ns;
  while (stamps_in_use_.count(stamp) > 0) ++stamp;
  stamps_in_use_.insert(stamp);
  return stamp;
}

Keyframe FleetMap::in_fleet_frame(const RobotEntry& robot, const Held& held) const {
  Keyframe keyframe = held.keyframe;
  // The robot's map frame is its odometry frame at keyframe 0 (the pose graph fixes vertex 0), so
  // before the graph placed a keyframe its odometry pose is the best map pose there is.
  keyframe.T_odom_sensor = *robot.T_fleet_robotmap * held.T_robotmap_sensor.value_or(held.keyframe.T_odom_sensor);
  return keyframe;
}

std::vector<Keyframe> FleetMap::add_keyframe(const std::string& robot_id, Keyframe keyframe) {
  const RobotEntry* robot = frames_.admit(robot_id);
  if (robot == nullptr) return {};
  RobotState& state = robots_[robot_id];
  state.seen = true;
  const std::int64_t robot_stamp = keyframe.stamp_ns;
  auto it = state.by_robot_stamp.find(robot_stamp);
  if (it == state.by_robot_stamp.end()) {
    const std::uint64_t id = ids_.fleet_id(robot->index, keyframe.id);
    keyframe.id = id;
    keyframe.stamp_ns = unique_stamp(robot_stamp);
    keyframe.cloud.stamp_ns = keyframe.stamp_ns;
    keyframe.cloud.seq = id;
    it = state.by_robot_stamp.emplace(robot_stamp, Held{std::move(keyframe), std::nullopt}).first;
  } else {
    // The same keyframe again (a republication): keep its fleet id and stamp, take the new cloud.
    keyframe.id = it->second.keyframe.id;
    keyframe.stamp_ns = it->second.keyframe.stamp_ns;
    keyframe.cloud.stamp_ns = keyframe.stamp_ns;
    keyframe.cloud.seq = keyframe.id;
    it->second.keyframe = std::move(keyframe);
  }
  const auto pose = state.latest_poses.find(robot_stamp);
  if (pose != state.latest_poses.end()) it->second.T_robotmap_sensor = pose->second;
  if (!robot->T_fleet_robotmap) return {};
  return {in_fleet_frame(*robot, it->second)};
}

bool FleetMap::set_poses(const std::string& robot_id, const Trajectory& poses_robotmap) {
  const RobotEntry* robot = frames_.admit(robot_id);
  if (robot == nullptr) return false;
  RobotState& state = robots_[robot_id];
  state.seen = true;
  state.latest_poses.clear();
  bool changed = false;
  for (const PoseStamped& pose : poses_robotmap) {
    state.latest_poses[pose.stamp_ns] = pose.T_frame_body;
    const auto it = state.by_robot_stamp.find(pose.stamp_ns);
    if (it == state.by_robot_stamp.end()) continue;
    if (!it->second.T_robotmap_sensor || it->second.T_robotmap_sensor->matrix() != pose.T_frame_body.matrix()) {
      it->second.T_robotmap_sensor = pose.T_frame_body;
      changed = true;
    }
  }
  return changed && robot->T_fleet_robotmap.has_value();
}

std::vector<Keyframe> FleetMap::set_frame(const std::string& robot_id, const Eigen::Isometry3d& T_fleet_robotmap) {
  const RobotEntry& robot = frames_.set_frame(robot_id, T_fleet_robotmap);
  std::vector<Keyframe> released;
  const auto state = robots_.find(robot_id);
  if (state == robots_.end()) return released;
  for (const auto& [stamp, held] : state->second.by_robot_stamp) released.push_back(in_fleet_frame(robot, held));
  return released;
}

std::optional<std::vector<Eigen::Vector2d>> FleetMap::people_in_fleet(const std::string& robot_id,
                                                                      const std::vector<Eigen::Vector2d>& detections) {
  const RobotEntry* robot = frames_.admit(robot_id);
  if (robot == nullptr) return std::nullopt;
  RobotState& state = robots_[robot_id];
  state.seen = true;
  if (robot->people_frame == PeopleFrame::kFleet) return detections;
  if (!robot->T_fleet_robotmap) {
    state.people_dropped += detections.size();
    return std::nullopt;
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(detections.size());
  for (const Eigen::Vector2d& d : detections) {
    // Detections lie on the floor of the robot's map; only the planar part of the frame applies.
    out.push_back((*robot->T_fleet_robotmap * Eigen::Vector3d(d.x(), d.y(), 0.0)).head<2>());
  }
  return out;
}

Trajectory FleetMap::poses() const {
  Trajectory poses;
  for (const auto& [robot_id, state] : robots_) {
    const RobotEntry* robot = frames_.find(robot_id);
    if (robot == nullptr || !robot->T_fleet_robotmap) continue;
    for (const auto& [stamp, held] : state.by_robot_stamp) {
      if (!held.T_robotmap_sensor) continue;
      poses.push_back({held.keyframe.stamp_ns, *robot->T_fleet_robotmap * *held.T_robotmap_sensor});
    }
  }
  std::sort(poses.begin(), poses.end(), [](const PoseStamped& a, const PoseStamped& b) { return a.stamp_ns < b.stamp_ns; });
  return poses;
}

PointCloud FleetMap::map_cloud() const {
  PointCloud map;
  map.frame_id = "map";
  for (const auto& [robot_id, state] : robots_) {
    const RobotEntry* robot = frames_.find(robot_id);
    if (robot == nullptr || !robot->T_fleet_robotmap) continue;
    for (const auto& [stamp, held] : state.by_robot_stamp) {
      const Keyframe keyframe = in_fleet_frame(*robot, held);
      append(map, transformed(keyframe.cloud, keyframe.T_odom_sensor, "map"));
      map.stamp_ns = std::max(map.stamp_ns, keyframe.stamp_ns);
    }
  }
  const std::int64_t stamp = map.stamp_ns;
  if (options_.map_voxel_m > 0) map = voxel_filter(map, options_.map_voxel_m);
  map.stamp_ns = stamp;
  map.frame_id = "map";
  return map;
}

std::size_t FleetMap::keyframes() const {
  std::size_t count = 0;
  for (const auto& [robot_id, state] : robots_) {
    const RobotEntry* robot = frames_.find(robot_id);
    if (robot != nullptr && robot->T_fleet_robotmap) count += state.by_robot_stamp.size();
  }
  return count;
}

std::vector<FleetRobotStatus> FleetMap::status() const {
  std::vector<FleetRobotStatus> out;
  for (const RobotEntry& robot : frames_.robots()) {
    FleetRobotStatus s;
    s.robot_id = robot.robot_id;
    s.listed = robot.listed;
    s.frame_known = robot.T_fleet_robotmap.has_value();
    const auto it = robots_.find(robot.robot_id);
    if (it != robots_.end()) {
      s.seen = it->second.seen;
      const std::size_t total = it->second.by_robot_stamp.size();
      (s.frame_known ? s.keyframes : s.held) = total;
      for (const auto& [stamp, held] : it->second.by_robot_stamp) s.posed += held.T_robotmap_sensor.has_value();
      s.people_dropped = it->second.people_dropped;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace semmap::fleet
