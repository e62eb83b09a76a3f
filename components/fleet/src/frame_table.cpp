#include "semmap/fleet/frame_table.hpp"

#include <stdexcept>

#include "semmap/core/fleet_robot_id.hpp"

namespace semmap::fleet {

FrameTable::FrameTable(const FleetMapOptions& options)
    : all_robots_(options.all_robots),
      default_T_(options.default_T_fleet_robotmap),
      default_people_frame_(options.default_people_frame) {
  if (auto e = options.Validate()) throw std::invalid_argument("fleet map: " + e->field + ": " + e->rule);
  for (const FleetRobotOptions& robot : options.robots) {
    add(robot.robot_id, robot.T_fleet_robotmap, robot.people_frame, true);
  }
}

bool FrameTable::accepts(const std::string& robot_id) const {
  if (robot_id.empty() || robot_id == kFleetRobotId) return false;
  return all_robots_ || entries_.count(robot_id) > 0;
}

const RobotEntry* FrameTable::admit(const std::string& robot_id) {
  if (!accepts(robot_id)) return nullptr;
  const auto it = entries_.find(robot_id);
  if (it != entries_.end()) return &it->second;
  return &add(robot_id, default_T_, default_people_frame_, false);
}

const RobotEntry* FrameTable::find(const std::string& robot_id) const {
  const auto it = entries_.find(robot_id);
  return it == entries_.end() ? nullptr : &it->second;
}

const RobotEntry& FrameTable::set_frame(const std::string& robot_id, const Eigen::Isometry3d& T_fleet_robotmap) {
  if (!T_fleet_robotmap.matrix().allFinite()) {
    throw std::invalid_argument("fleet map: the frame of robot '" + robot_id + "' is not finite");
  }
  if (!admit(robot_id)) {
    throw std::invalid_argument("fleet map: robot '" + robot_id + "' is not one the fleet map takes");
  }
  RobotEntry& entry = entries_.at(robot_id);
  entry.T_fleet_robotmap = T_fleet_robotmap;
  return entry;
}

std::vector<RobotEntry> FrameTable::robots() const {
  std::vector<RobotEntry> robots(entries_.size());
  for (const auto& [id, entry] : entries_) robots[entry.index] = entry;
  return robots;
}

RobotEntry& FrameTable::add(const std::string& robot_id, std::optional<Eigen::Isometry3d> T, PeopleFrame frame,
                            bool listed) {
  RobotEntry entry{robot_id, entries_.size(), std::move(T), frame, listed};
  return entries_.emplace(robot_id, std::move(entry)).first->second;
}

}  // namespace semmap::fleet
