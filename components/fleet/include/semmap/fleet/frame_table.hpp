#pragma once
// The robots the fleet map takes, each with its index (for fleet ids), its frame in the fleet
// frame (known from the config, or set later at run time by an alignment) and the frame of its
// people detections.

#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "semmap/fleet/fleet_options.hpp"

namespace semmap::fleet {

struct RobotEntry {
  std::string robot_id;
  std::size_t index = 0;
  std::optional<Eigen::Isometry3d> T_fleet_robotmap;
  PeopleFrame people_frame = PeopleFrame::kRobotMap;
  bool listed = false;  // named in the options (else taken by all_robots)
};

class FrameTable {
 public:
  // Throws std::invalid_argument when options.Validate() fails.
  explicit FrameTable(const FleetMapOptions& options);

  // Whether the fleet map takes this robot's data (never the fleet's own).
  bool accepts(const std::string& robot_id) const;
  // The robot's entry, adding an unlisted robot on first sight when all_robots; nullptr for a
  // robot that is not taken.
  const RobotEntry* admit(const std::string& robot_id);
  const RobotEntry* find(const std::string& robot_id) const;
  // Sets (or replaces) a robot's frame; admits it when it is taken. Throws std::invalid_argument
  // for a robot the fleet does not take or a transform that is not finite.
  const RobotEntry& set_frame(const std::string& robot_id, const Eigen::Isometry3d& T_fleet_robotmap);
  // Every robot, by index.
  std::vector<RobotEntry> robots() const;

 private:
  RobotEntry& add(const std::string& robot_id, std::optional<Eigen::Isometry3d> T, PeopleFrame frame, bool listed);

  bool all_robots_;
  std::optional<Eigen::Isometry3d> default_T_;
  PeopleFrame default_people_frame_;
  std::map<std::string, RobotEntry> entries_;
};

}  // namespace semmap::fleet
