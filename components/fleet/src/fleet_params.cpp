#include "semmap/fleet/fleet_params.hpp"

#include <cmath>

#include "semmap/core/fleet_robot_id.hpp"
#include "semmap/core/robot_id.hpp"

namespace semmap::fleet {
namespace {

constexpr double kDegToRad = M_PI / 180.0;

Eigen::Isometry3d read_frame(const config::Node& frame) {
  const double x_m = frame.required<double>("x_m");
  const double y_m = frame.required<double>("y_m");
  const double z_m = frame.optional("z_m", 0.0);
  const double yaw_deg = frame.optional("yaw_deg", 0.0);
  for (const auto& [key, value] : {std::pair{"x_m", x_m}, {"y_m", y_m}, {"z_m", z_m}, {"yaw_deg", yaw_deg}}) {
    if (!std::isfinite(value)) frame.fail(key, "must be finite");
  }
  return planar_frame(x_m, y_m, z_m, yaw_deg * kDegToRad);
}

PeopleFrame read_people_frame(const config::Node& node, const std::string& key, PeopleFrame default_value) {
  const std::string word = node.optional<std::string>(key, default_value == PeopleFrame::kFleet ? "fleet" : "robot_map");
  if (word == "robot_map") return PeopleFrame::kRobotMap;
  if (word == "fleet") return PeopleFrame::kFleet;
  node.fail(key, "must be robot_map or fleet (got '" + word + "')");
}

}  // namespace

FleetMapOptions read_fleet_map_options(const config::Node& params) {
  FleetMapOptions options;
  std::vector<config::Node> listed;
  bool is_list = true;
  try {
    listed = params.required_children("robots");
  } catch (const config::ConfigError&) {
    is_list = false;
  }
  if (!is_list) {
    std::string word;
    try {
      word = params.required<std::string>("robots");
    } catch (const config::ConfigError&) {
      params.fail("robots", "must be a list of {id, T_fleet_robotmap, people_frame} or the word all");
    }
    if (word != "all") params.fail("robots", "must be a list of robots or the word all (got '" + word + "')");
    options.all_robots = true;
  }
  for (std::size_t i = 0; i < listed.size(); ++i) {
    const config::Node& robot = listed[i];
    FleetRobotOptions r;
    r.robot_id = robot.required<std::string>("id");
    if (auto problem = robot_id_problem(r.robot_id)) robot.fail("id", *problem);
    if (r.robot_id == kFleetRobotId) {
      robot.fail("id", std::string("'") + kFleetRobotId + "' is the fleet map's own id, not a robot's");
    }
    for (std::size_t j = 0; j < i; ++j) {
      if (options.robots[j].robot_id == r.robot_id) robot.fail("id", "robot '" + r.robot_id + "' is listed twice");
    }
    if (auto frame = robot.optional_child("T_fleet_robotmap")) r.T_fleet_robotmap = read_frame(*frame);
    r.people_frame = read_people_frame(robot, "people_frame", PeopleFrame::kRobotMap);
    options.robots.push_back(std::move(r));
  }
  const std::string others = params.optional<std::string>("other_robots", options.all_robots ? "take" : "ignore");
  if (others != "take" && others != "ignore") params.fail("other_robots", "must be take or ignore (got '" + others + "')");
  if (options.all_robots && others == "ignore") params.fail("other_robots", "robots: all takes every robot");
  options.all_robots = others == "take";
  if (auto frame = params.optional_child("default_T_fleet_robotmap")) options.default_T_fleet_robotmap = read_frame(*frame);
  options.default_people_frame = read_people_frame(params, "default_people_frame", PeopleFrame::kRobotMap);
  const int stride = params.optional("id_stride", 1'000'000);
  params.check(require_positive("id_stride", stride));
  options.id_stride = static_cast<std::uint64_t>(stride);
  options.map_voxel_m = params.optional("map_voxel_m", options.map_voxel_m);
  params.check(options.Validate());
  return options;
}

}  // namespace semmap::fleet
