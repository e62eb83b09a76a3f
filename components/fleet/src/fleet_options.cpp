#include "semmap/fleet/fleet_options.hpp"

#include <limits>
#include <set>

#include "semmap/core/fleet_robot_id.hpp"

namespace semmap::fleet {
namespace {

bool finite(const Eigen::Isometry3d& T) { return T.matrix().allFinite(); }

}  // namespace

Eigen::Isometry3d planar_frame(double x_m, double y_m, double z_m, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x_m, y_m, z_m);
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

std::optional<OptionError> FleetMapOptions::Validate() const {
  if (robots.empty() && !all_robots) return OptionError{"robots", "lists no robot (give a list, or all)"};
  std::set<std::string> ids;
  for (std::size_t i = 0; i < robots.size(); ++i) {
    const FleetRobotOptions& robot = robots[i];
    const std::string field = "robots[" + std::to_string(i) + "]";
    if (robot.robot_id.empty()) return OptionError{field + ".id", "must not be empty"};
    if (robot.robot_id == kFleetRobotId) {
      return OptionError{field + ".id", std::string("'") + kFleetRobotId + "' is the fleet map's own id, not a robot's"};
    }
    if (!ids.insert(robot.robot_id).second) {
      return OptionError{field + ".id", "robot '" + robot.robot_id + "' is listed twice"};
    }
    if (robot.T_fleet_robotmap && !finite(*robot.T_fleet_robotmap)) {
      return OptionError{field + ".T_fleet_robotmap", "must be finite"};
    }
  }
  if (default_T_fleet_robotmap && !finite(*default_T_fleet_robotmap)) {
    return OptionError{"default_T_fleet_robotmap", "must be finite"};
  }
  if (auto e = require_positive("id_stride", id_stride)) return e;
  // Every listed robot's ids must fit: the last index times the stride must not overflow.
  if (!robots.empty() && id_stride > std::numeric_limits<std::uint64_t>::max() / robots.size()) {
    return OptionError{"id_stride", "times the number of robots overflows 64 bits (got " + std::to_string(id_stride) + ")"};
  }
  if (auto e = require_non_negative("map_voxel_m", map_voxel_m)) return e;
  return std::nullopt;
}

}  // namespace semmap::fleet
