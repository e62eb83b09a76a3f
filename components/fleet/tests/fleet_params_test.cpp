#include <gtest/gtest.h>

#include <cmath>

#include "semmap/fleet/fleet_params.hpp"

namespace semmap::fleet {
namespace {

std::string error_of(const std::string& yaml) {
  try {
    config::Node params = config::Node::from_string(yaml, "fleet.yaml");
    read_fleet_map_options(params);
    params.check_all_keys_used();
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(FleetParams, ReadsRobotsFramesAndPeopleFrames) {
  const config::Node params = config::Node::from_string(
      "robots:\n"
      "  - {id: robot1, T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2}, people_frame: fleet}\n"
      "  - {id: robot2, T_fleet_robotmap: {x_m: 3, y_m: 37.775, z_m: 1.2, yaw_deg: 90}}\n"
      "  - {id: robot3}\n"
      "id_stride: 1000\n"
      "map_voxel_m: 0.2\n",
      "fleet.yaml");
  const FleetMapOptions o = read_fleet_map_options(params);
  params.check_all_keys_used();
  ASSERT_EQ(o.robots.size(), 3u);
  EXPECT_EQ(o.robots[0].people_frame, PeopleFrame::kFleet);
  EXPECT_EQ(o.robots[1].people_frame, PeopleFrame::kRobotMap);
  EXPECT_TRUE(o.robots[1].T_fleet_robotmap->isApprox(planar_frame(3, 37.775, 1.2, M_PI / 2)));
  EXPECT_FALSE(o.robots[2].T_fleet_robotmap) << "no frame: held until aligned";
  EXPECT_FALSE(o.all_robots);
  EXPECT_EQ(o.id_stride, 1000u);
  EXPECT_DOUBLE_EQ(o.map_voxel_m, 0.2);
}

TEST(FleetParams, AllTakesEveryRobot) {
  const config::Node params =
      config::Node::from_string("robots: all\ndefault_T_fleet_robotmap: {x_m: 0, y_m: 0}\n", "fleet.yaml");
  const FleetMapOptions o = read_fleet_map_options(params);
  params.check_all_keys_used();
  EXPECT_TRUE(o.all_robots);
  EXPECT_TRUE(o.robots.empty());
  EXPECT_TRUE(o.default_T_fleet_robotmap->isApprox(Eigen::Isometry3d::Identity()));
}

TEST(FleetParams, BadInputNamesFileLineAndKey) {
  EXPECT_EQ(error_of("robots:\n  - {id: r1}\n  - {id: r1}\n"), "fleet.yaml:3: robots[1].id: robot 'r1' is listed twice");
  EXPECT_EQ(error_of("robots:\n  - {id: fleet}\n"), "fleet.yaml:2: robots[0].id: 'fleet' is the fleet map's own id, not a robot's");
  EXPECT_NE(error_of("robots: some\n").find("fleet.yaml:1: robots: must be a list of robots or the word all (got 'some')"),
            std::string::npos);
  EXPECT_NE(error_of("robots:\n  - {id: r1, T_fleet_robotmap: {x_m: 1, y_m: 2, yaw: 3}}\n").find("robots[0].T_fleet_robotmap.yaw"),
            std::string::npos);
  EXPECT_NE(error_of("robots:\n  - {id: r1, people_frame: world}\n").find("robots[0].people_frame: must be robot_map or fleet"),
            std::string::npos);
  EXPECT_NE(error_of("robots:\n  - {id: r1}\nid_stride: 0\n").find("id_stride: must be > 0"), std::string::npos);
  EXPECT_NE(error_of("robots:\n  - {id: r1, T_fleet_robotmap: {x_m: .nan, y_m: 0}}\n").find("robots[0].T_fleet_robotmap.x_m: expected a number"),
            std::string::npos);
  EXPECT_NE(error_of("robots: []\n").find("robots: lists no robot"), std::string::npos);
  EXPECT_NE(error_of("robots: all\nother_robots: ignore\n").find("other_robots"), std::string::npos);
}

}  // namespace
}  // namespace semmap::fleet
