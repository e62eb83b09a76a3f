#include "semmap/fleet/fleet_map.hpp"

#include <algorithm>
#include <iterator>
#include <stdexcept>

#include "semmap/core/cloud_filters.hpp"

namespace semmap::fleet {

FleetMap::FleetMap(const FleetMapOptions& options) : options_(options), frames_(options), ids_(options.id_stride) {}

std::int64_t FleetMap::unique_stamp(std::int64_t robot_stamp_ns) {
  std::int64_t stamp = robot_stamp_ns;
  while (stamps_in_use_.count(stamp) > 0) ++stamp;
  stamps_in_use_.insert(stamp);
  return stamp;
}

std::optional<Eigen::Isometry3d> FleetMap::frame_of(const RobotEntry& robot, const RobotState& state,
                                                   std::size_t session) const {
  if (session == 0) return robot.T_fleet_robotmap;
  return state.sessions.at(session).T_fleet_sessionmap;
}

Keyframe FleetMap::in_fleet_frame(const Eigen::Isometry3d& T_fleet_sessionmap, const Held& held) const {
  Keyframe keyframe = held.keyframe;
  // The robot's map frame is its odometry frame at keyframe 0 (the pose graph fixes vertex 0), so
  // before the graph placed a keyframe its odometry pose is the best map pose there is.
  keyframe.T_odom_sensor = T_fleet_sessionmap * held.T_robotmap_sensor.value_or(held.keyframe.T_odom_sensor);
  return keyframe;
}

std::vector<Keyframe> FleetMap::released(const RobotEntry& robot, const RobotState& state, std::size_t session) const {
  std::vector<Keyframe> out;
  const auto T = frame_of(robot, state, session);
  if (!T) return out;
  for (const auto& [stamp, held] : state.by_robot_stamp) {
    if (held.session == session) out.push_back(in_fleet_frame(*T, held));
  }
  return out;
}

std::vector<Keyframe> FleetMap::add_keyframe(const std::string& robot_id, Keyframe keyframe) {
  const RobotEntry* robot = frames_.admit(robot_id);
  if (robot == nullptr) return {};
  RobotState& state = robots_[robot_id];
  state.seen = true;
  const std::int64_t robot_stamp = keyframe.stamp_ns;
  auto it = state.by_robot_stamp.find(robot_stamp);
  if (it == state.by_robot_stamp.end()) {
    std::size_t session_index = 0;
    if (state.sessions.empty()) {
      state.sessions.push_back(Session{std::nullopt, 0, 0, robot_stamp});
    } else if (robot_stamp < state.sessions.back().first_stamp_ns) {
      // Older than the current session: a late keyframe of an earlier run (the killed pipeline's
      // last one, delivered after the new run's first). It belongs to the session of its time.
      session_index = state.sessions.size() - 1;
      while (session_index > 0 && robot_stamp < state.sessions[session_index].first_stamp_ns) --session_index;
    } else if (keyframe.id <= state.sessions.back().max_keyframe_id) {
      // The robot's ids start again: its pipeline restarted in a new, unknown odometry frame. Its
      // block of fleet ids starts kSessionIdGap after the last session's highest, so that late
      // keyframes of that session still fit in its own block.
      const Session& last = state.sessions.back();
      state.sessions.push_back(
          Session{std::nullopt, last.id_offset + last.max_keyframe_id + 1 + kSessionIdGap, 0, robot_stamp});
      session_index = state.sessions.size() - 1;
    } else {
      session_index = state.sessions.size() - 1;
    }
    Session& session = state.sessions[session_index];
    if (session_index + 1 < state.sessions.size() &&
        session.id_offset + keyframe.id >= state.sessions[session_index + 1].id_offset) {
      throw std::out_of_range("fleet map: robot '" + robot_id + "': a late keyframe " + std::to_string(keyframe.id) +
                              " of an earlier session does not fit before the next session's fleet ids");
    }
    session.max_keyframe_id = std::max(session.max_keyframe_id, keyframe.id);
    const std::uint64_t id = ids_.fleet_id(robot->index, session.id_offset + keyframe.id);
    keyframe.id = id;
    keyframe.stamp_ns = unique_stamp(robot_stamp);
    keyframe.cloud.stamp_ns = keyframe.stamp_ns;
    keyframe.cloud.seq = id;
    it = state.by_robot_stamp.emplace(robot_stamp, Held{std::move(keyframe), std::nullopt, session_index})
             .first;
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
  const auto T = frame_of(*robot, state, it->second.session);
  if (!T) return {};
  return {in_fleet_frame(*T, it->second)};
}

bool FleetMap::set_poses(const std::string& robot_id, const Trajectory& poses_robotmap) {
  const RobotEntry* robot = frames_.admit(robot_id);
  if (robot == nullptr) return false;
  RobotState& state = robots_[robot_id];
  state.seen = true;
  // Not cleared: a restarted pose graph publishes only its own session's keyframes, and the
  // earlier sessions keep their last poses.
  bool changed = false;
  for (const PoseStamped& pose : poses_robotmap) {
    state.latest_poses[pose.stamp_ns] = pose.T_frame_body;
    const auto it = state.by_robot_stamp.find(pose.stamp_ns);
    if (it == state.by_robot_stamp.end()) continue;
    if (!it->second.T_robotmap_sensor || it->second.T_robotmap_sensor->matrix() != pose.T_frame_body.matrix()) {
      it->second.T_robotmap_sensor = pose.T_frame_body;
      changed = changed || frame_of(*robot, state, it->second.session).has_value();
    }
  }
  return changed;
}

std::vector<Keyframe> FleetMap::set_frame(const std::string& robot_id, const Eigen::Isometry3d& T_fleet_robotmap) {
  const RobotEntry& robot = frames_.set_frame(robot_id, T_fleet_robotmap);
  const auto state = robots_.find(robot_id);
  if (state == robots_.end()) return {};
  return released(robot, state->second, 0);
}

std::vector<Keyframe> FleetMap::set_session_frame(const std::string& robot_id, std::size_t session,
                                                  const Eigen::Isometry3d& T_fleet_sessionmap) {
  if (session == 0) return set_frame(robot_id, T_fleet_sessionmap);
  const auto state = robots_.find(robot_id);
  const RobotEntry* robot = frames_.find(robot_id);
  if (state == robots_.end() || robot == nullptr || session >= state->second.sessions.size()) {
    throw std::invalid_argument("fleet map: robot '" + robot_id + "' has no session " + std::to_string(session));
  }
  if (!T_fleet_sessionmap.matrix().allFinite()) {
    throw std::invalid_argument("fleet map: the frame of robot '" + robot_id + "' session " +
                                std::to_string(session) + " is not finite");
  }
  state->second.sessions[session].T_fleet_sessionmap = T_fleet_sessionmap;
  return released(*robot, state->second, session);
}

std::vector<FleetMap::SessionKey> FleetMap::unaligned_sessions() const {
  std::vector<SessionKey> out;
  for (const RobotEntry& robot : frames_.robots()) {
    const auto state = robots_.find(robot.robot_id);
    if (state == robots_.end()) continue;
    for (std::size_t s = 0; s < state->second.sessions.size(); ++s) {
      if (!frame_of(robot, state->second, s)) out.push_back({robot.robot_id, s});
    }
  }
  return out;
}

std::vector<Keyframe> FleetMap::session_keyframes(const SessionKey& key) const {
  std::vector<Keyframe> out;
  const auto state = robots_.find(key.robot_id);
  if (state == robots_.end()) return out;
  for (const auto& [stamp, held] : state->second.by_robot_stamp) {
    if (held.session != key.session) continue;
    Keyframe keyframe = held.keyframe;
    keyframe.T_odom_sensor = held.T_robotmap_sensor.value_or(held.keyframe.T_odom_sensor);
    out.push_back(std::move(keyframe));
  }
  return out;
}

std::size_t FleetMap::session_keyframes_count(const SessionKey& key) const {
  const auto state = robots_.find(key.robot_id);
  if (state == robots_.end()) return 0;
  std::size_t count = 0;
  for (const auto& [stamp, held] : state->second.by_robot_stamp) count += held.session == key.session;
  return count;
}

std::optional<Eigen::Isometry3d> FleetMap::last_pose_before(const SessionKey& key) const {
  const auto state = robots_.find(key.robot_id);
  const RobotEntry* robot = frames_.find(key.robot_id);
  if (state == robots_.end() || robot == nullptr) return std::nullopt;
  std::optional<Eigen::Isometry3d> last;
  for (const auto& [stamp, held] : state->second.by_robot_stamp) {  // by stamp: the last one wins
    if (held.session >= key.session) continue;
    if (const auto T = frame_of(*robot, state->second, held.session)) last = in_fleet_frame(*T, held).T_odom_sensor;
  }
  return last;
}

std::vector<Keyframe> FleetMap::fleet_keyframes() const {
  std::vector<Keyframe> out;
  for (const auto& [robot_id, state] : robots_) {
    const RobotEntry* robot = frames_.find(robot_id);
    if (robot == nullptr) continue;
    for (std::size_t s = 0; s < state.sessions.size(); ++s) {
      std::vector<Keyframe> session = released(*robot, state, s);
      std::move(session.begin(), session.end(), std::back_inserter(out));
    }
  }
  std::sort(out.begin(), out.end(), [](const Keyframe& a, const Keyframe& b) { return a.stamp_ns < b.stamp_ns; });
  return out;
}

std::optional<std::vector<Eigen::Vector2d>> FleetMap::people_in_fleet(const std::string& robot_id,
                                                                      const std::vector<Eigen::Vector2d>& detections) {
  const RobotEntry* robot = frames_.admit(robot_id);
  if (robot == nullptr) return std::nullopt;
  RobotState& state = robots_[robot_id];
  state.seen = true;
  if (robot->people_frame == PeopleFrame::kFleet) return detections;
  // The robot's current session (its detector runs in the latest map frame).
  const auto T = frame_of(*robot, state, state.sessions.empty() ? 0 : state.sessions.size() - 1);
  if (!T) {
    state.people_dropped += detections.size();
    return std::nullopt;
  }
  std::vector<Eigen::Vector2d> out;
  out.reserve(detections.size());
  for (const Eigen::Vector2d& d : detections) {
    // Detections lie on the floor of the robot's map; only the planar part of the frame applies.
    out.push_back((*T * Eigen::Vector3d(d.x(), d.y(), 0.0)).head<2>());
  }
  return out;
}

Trajectory FleetMap::poses() const {
  Trajectory poses;
  for (const auto& [robot_id, state] : robots_) {
    const RobotEntry* robot = frames_.find(robot_id);
    if (robot == nullptr) continue;
    for (const auto& [stamp, held] : state.by_robot_stamp) {
      const auto T = frame_of(*robot, state, held.session);
      if (!held.T_robotmap_sensor || !T) continue;
      poses.push_back({held.keyframe.stamp_ns, *T * *held.T_robotmap_sensor});
    }
  }
  std::sort(poses.begin(), poses.end(), [](const PoseStamped& a, const PoseStamped& b) { return a.stamp_ns < b.stamp_ns; });
  return poses;
}

PointCloud FleetMap::map_cloud() const {
  PointCloud map;
  map.frame_id = "map";
  for (const Keyframe& keyframe : fleet_keyframes()) {
    append(map, transformed(keyframe.cloud, keyframe.T_odom_sensor, "map"));
    map.stamp_ns = std::max(map.stamp_ns, keyframe.stamp_ns);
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
    if (robot == nullptr) continue;
    for (const auto& [stamp, held] : state.by_robot_stamp) count += frame_of(*robot, state, held.session).has_value();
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
      const RobotState& state = it->second;
      s.seen = state.seen;
      s.sessions = state.sessions.size();
      if (!state.sessions.empty()) s.frame_known = frame_of(robot, state, state.sessions.size() - 1).has_value();
      for (const auto& [stamp, held] : state.by_robot_stamp) {
        (frame_of(robot, state, held.session) ? s.keyframes : s.held) += 1;
        s.posed += held.T_robotmap_sensor.has_value();
      }
      s.people_dropped = state.people_dropped;
    }
    out.push_back(s);
  }
  return out;
}

}  // namespace semmap::fleet
