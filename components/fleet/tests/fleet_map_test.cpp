#include <gtest/gtest.h>

#include <cmath>

#include "semmap/fleet/fleet_map.hpp"

namespace semmap::fleet {
namespace {

Keyframe keyframe(std::uint64_t id, std::int64_t stamp_ns, double x_m) {
  Keyframe k;
  k.id = id;
  k.stamp_ns = stamp_ns;
  k.T_odom_sensor.translation() = Eigen::Vector3d(x_m, 0, 0);
  k.cloud.points = {Eigen::Vector3f(1, 0, 0), Eigen::Vector3f(0, 1, 0)};
  return k;
}

Trajectory graph_poses(const std::vector<std::pair<std::int64_t, double>>& stamp_and_x) {
  Trajectory t;
  for (const auto& [stamp, x] : stamp_and_x) {
    PoseStamped p;
    p.stamp_ns = stamp;
    p.T_frame_body.translation() = Eigen::Vector3d(x, 0, 0);
    t.push_back(p);
  }
  return t;
}

FleetMapOptions two_robots() {
  FleetMapOptions o;
  o.robots.push_back({"robot1", planar_frame(3, 2, 1.2, 0.0), PeopleFrame::kRobotMap});
  o.robots.push_back({"robot2", planar_frame(3, 37, 1.2, M_PI / 2), PeopleFrame::kRobotMap});
  o.map_voxel_m = 0;
  return o;
}

TEST(FleetOptions, DefaultsNeedARobotAndTheExampleValidates) {
  EXPECT_EQ(FleetMapOptions{}.Validate()->field, "robots");
  EXPECT_FALSE(two_robots().Validate());
  FleetMapOptions all;
  all.all_robots = true;
  EXPECT_FALSE(all.Validate());
}

TEST(FleetOptions, RejectsTwiceListedFleetIdAndBadNumbers) {
  FleetMapOptions o = two_robots();
  o.robots[1].robot_id = "robot1";
  EXPECT_EQ(o.Validate()->field, "robots[1].id");
  EXPECT_NE(o.Validate()->rule.find("listed twice"), std::string::npos);
  o = two_robots();
  o.robots[0].robot_id = "fleet";
  EXPECT_EQ(o.Validate()->field, "robots[0].id");
  o = two_robots();
  o.id_stride = 0;
  EXPECT_EQ(o.Validate()->field, "id_stride");
  o = two_robots();
  o.map_voxel_m = -1;
  EXPECT_EQ(o.Validate()->field, "map_voxel_m");
  o = two_robots();
  o.robots[0].T_fleet_robotmap->translation().x() = NAN;
  EXPECT_EQ(o.Validate()->field, "robots[0].T_fleet_robotmap");
}

TEST(FleetIds, RobotIndexTimesStridePlusIdAndBack) {
  const FleetIdScheme ids(1'000'000);
  EXPECT_EQ(ids.fleet_id(0, 7), 7u);
  EXPECT_EQ(ids.fleet_id(1, 7), 1'000'007u);
  EXPECT_EQ(ids.split(2'000'042), (std::pair<std::size_t, std::uint64_t>{2, 42}));
  EXPECT_THROW(ids.fleet_id(0, 1'000'000), std::out_of_range);
  EXPECT_THROW(FleetIdScheme(0), std::invalid_argument);
  EXPECT_THROW(FleetIdScheme(1ULL << 63).fleet_id(2, 0), std::out_of_range);
}

TEST(FrameTable, TakesListedRobotsOnlyAndNeverTheFleet) {
  FrameTable table(two_robots());
  EXPECT_TRUE(table.accepts("robot1"));
  EXPECT_FALSE(table.accepts("robot3"));
  EXPECT_FALSE(table.accepts("fleet"));
  EXPECT_EQ(table.admit("robot3"), nullptr);
  EXPECT_EQ(table.admit("robot2")->index, 1u);
  EXPECT_THROW(table.set_frame("robot3", Eigen::Isometry3d::Identity()), std::invalid_argument);

  FleetMapOptions all;
  all.all_robots = true;
  FrameTable open(all);
  EXPECT_FALSE(open.accepts("fleet"));
  EXPECT_EQ(open.admit("b")->index, 0u);  // in order of first sight
  EXPECT_EQ(open.admit("a")->index, 1u);
  EXPECT_FALSE(open.find("a")->T_fleet_robotmap);
}

TEST(FleetMap, KeyframesGetFleetIdsUniqueStampsAndFleetPoses) {
  FleetMap fleet(two_robots());
  // Both robots' clocks start together: the same stamps.
  ASSERT_EQ(fleet.add_keyframe("robot1", keyframe(0, 1'000, 0.0)).size(), 1u);
  const std::vector<Keyframe> second = fleet.add_keyframe("robot2", keyframe(0, 1'000, 0.0));
  ASSERT_EQ(second.size(), 1u);
  EXPECT_EQ(second[0].id, 1'000'000u);
  EXPECT_EQ(second[0].stamp_ns, 1'001) << "robot1 holds 1000 ns: robot2's keyframe moves on by 1 ns";
  EXPECT_EQ(second[0].cloud.stamp_ns, 1'001);
  // Before its graph placed it, a keyframe sits at its odometry pose in the robot's frame.
  EXPECT_TRUE(second[0].T_odom_sensor.isApprox(planar_frame(3, 37, 1.2, M_PI / 2)));
  EXPECT_TRUE(fleet.poses().empty()) << "no pose graph poses yet";

  EXPECT_FALSE(fleet.add_keyframe("robot3", keyframe(0, 5, 0)).size()) << "not listed: ignored";
  EXPECT_FALSE(fleet.add_keyframe("fleet", keyframe(0, 5, 0)).size());

  EXPECT_TRUE(fleet.set_poses("robot2", graph_poses({{1'000, 0.5}})));
  EXPECT_FALSE(fleet.set_poses("robot2", graph_poses({{1'000, 0.5}}))) << "the same poses change nothing";
  const Trajectory poses = fleet.poses();
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_EQ(poses[0].stamp_ns, 1'001);
  // robot2's frame is turned by 90 deg: its x is the fleet's y.
  EXPECT_TRUE(poses[0].T_frame_body.translation().isApprox(Eigen::Vector3d(3, 37.5, 1.2)));
}

TEST(FleetMap, PosesBeforeTheirKeyframeApplyWhenItArrives) {
  FleetMap fleet(two_robots());
  EXPECT_FALSE(fleet.set_poses("robot1", graph_poses({{10, 2.0}, {20, 3.0}})));
  fleet.add_keyframe("robot1", keyframe(0, 10, 1.9));
  const Trajectory poses = fleet.poses();
  ASSERT_EQ(poses.size(), 1u);
  EXPECT_TRUE(poses[0].T_frame_body.translation().isApprox(Eigen::Vector3d(5, 2, 1.2)));
}

TEST(FleetMap, ARobotWithoutAFrameIsHeldUntilItIsSet) {
  FleetMapOptions o = two_robots();
  o.robots[1].T_fleet_robotmap.reset();
  FleetMap fleet(o);
  EXPECT_TRUE(fleet.add_keyframe("robot2", keyframe(0, 10, 0.0)).empty());
  EXPECT_TRUE(fleet.add_keyframe("robot2", keyframe(1, 20, 1.0)).empty());
  EXPECT_FALSE(fleet.set_poses("robot2", graph_poses({{10, 0.0}, {20, 1.0}})));
  EXPECT_FALSE(fleet.people_in_fleet("robot2", {{1.0, 0.0}}));
  std::vector<FleetRobotStatus> status = fleet.status();
  ASSERT_EQ(status.size(), 2u);
  EXPECT_FALSE(status[0].seen) << "robot1 sent nothing";
  EXPECT_TRUE(status[1].seen);
  EXPECT_FALSE(status[1].frame_known);
  EXPECT_EQ(status[1].held, 2u);
  EXPECT_EQ(status[1].people_dropped, 1u);
  EXPECT_EQ(fleet.keyframes(), 0u);
  EXPECT_TRUE(fleet.poses().empty());

  const std::vector<Keyframe> released = fleet.set_frame("robot2", planar_frame(10, 0, 0, 0));
  ASSERT_EQ(released.size(), 2u);
  EXPECT_EQ(released[1].id, 1'000'001u);
  EXPECT_TRUE(released[1].T_odom_sensor.translation().isApprox(Eigen::Vector3d(11, 0, 0)));
  EXPECT_EQ(fleet.poses().size(), 2u);
  EXPECT_EQ(fleet.status()[1].keyframes, 2u);
  EXPECT_EQ(fleet.status()[1].held, 0u);
}

TEST(FleetMap, PeopleTransformedByTheRobotsFrameOrPassedOn) {
  FleetMapOptions o = two_robots();
  o.robots[0].people_frame = PeopleFrame::kFleet;
  FleetMap fleet(o);
  const auto same = fleet.people_in_fleet("robot1", {{4.0, 5.0}});
  ASSERT_TRUE(same);
  EXPECT_TRUE((*same)[0].isApprox(Eigen::Vector2d(4, 5)));
  const auto turned = fleet.people_in_fleet("robot2", {{1.0, 0.0}});
  ASSERT_TRUE(turned);
  EXPECT_TRUE((*turned)[0].isApprox(Eigen::Vector2d(3, 38)));
  EXPECT_FALSE(fleet.people_in_fleet("robot9", {{1.0, 0.0}}));
}

TEST(FleetMap, MapCloudHoldsEveryRobotsKeyframesAtFleetPoses) {
  FleetMap fleet(two_robots());
  fleet.add_keyframe("robot1", keyframe(0, 10, 0.0));
  fleet.add_keyframe("robot2", keyframe(0, 10, 0.0));
  fleet.set_poses("robot1", graph_poses({{10, 1.0}}));
  const PointCloud map = fleet.map_cloud();
  EXPECT_EQ(map.frame_id, "map");
  ASSERT_EQ(map.size(), 4u);
  // robot1's keyframe at its graph pose x = 1 in its frame (3, 2, 1.2): point (1, 0, 0) -> (5, 2, 1.2).
  EXPECT_TRUE(map.points[0].isApprox(Eigen::Vector3f(5, 2, 1.2f)));
  // robot2's at its odometry pose (no graph pose yet), frame turned by 90 deg: (1, 0, 0) -> (3, 38, 1.2).
  EXPECT_TRUE(map.points[2].isApprox(Eigen::Vector3f(3, 38, 1.2f)));

  FleetMapOptions voxel = two_robots();
  voxel.map_voxel_m = 10;  // one voxel for both points of each robot
  FleetMap coarse(voxel);
  coarse.add_keyframe("robot1", keyframe(0, 10, 0.0));
  EXPECT_EQ(coarse.map_cloud().size(), 1u);
}

TEST(FleetMap, ARepublishedKeyframeKeepsItsFleetIdAndStamp) {
  FleetMap fleet(two_robots());
  fleet.add_keyframe("robot1", keyframe(0, 10, 0.0));
  fleet.add_keyframe("robot2", keyframe(0, 10, 0.0));
  const std::vector<Keyframe> again = fleet.add_keyframe("robot2", keyframe(0, 10, 0.0));
  ASSERT_EQ(again.size(), 1u);
  EXPECT_EQ(again[0].stamp_ns, 11);
  EXPECT_EQ(fleet.keyframes(), 2u);
}

TEST(FleetMap, ARestartedRobotOpensASessionHeldUntilAlignedAndKeepsWhatWasMerged) {
  FleetMap fleet(two_robots());
  fleet.add_keyframe("robot1", keyframe(0, 10, 0.0));
  fleet.add_keyframe("robot1", keyframe(1, 20, 1.0));
  fleet.set_poses("robot1", graph_poses({{10, 0.0}, {20, 1.1}}));
  ASSERT_EQ(fleet.poses().size(), 2u);
  EXPECT_TRUE(fleet.unaligned_sessions().empty());

  // The pipeline restarts: ids from 0 again, a new odometry frame (where the robot stood then).
  EXPECT_TRUE(fleet.add_keyframe("robot1", keyframe(0, 30, 0.0)).empty()) << "a new session's frame is unknown";
  EXPECT_TRUE(fleet.add_keyframe("robot1", keyframe(1, 40, 1.0)).empty());
  // The restarted pose graph publishes only its own keyframes: the first session keeps its poses.
  EXPECT_FALSE(fleet.set_poses("robot1", graph_poses({{30, 0.0}, {40, 0.9}})));
  Trajectory poses = fleet.poses();
  ASSERT_EQ(poses.size(), 2u) << "the merged keyframes stay, the new ones are held";
  EXPECT_TRUE(poses[1].T_frame_body.translation().isApprox(Eigen::Vector3d(4.1, 2, 1.2)));
  EXPECT_EQ(fleet.keyframes(), 2u);
  std::vector<FleetRobotStatus> status = fleet.status();
  EXPECT_EQ(status[0].sessions, 2u);
  EXPECT_FALSE(status[0].frame_known);
  EXPECT_EQ(status[0].held, 2u);
  EXPECT_EQ(status[0].keyframes, 2u);
  EXPECT_FALSE(fleet.people_in_fleet("robot1", {{0.0, 0.0}})) << "detections of the unaligned session";

  const std::vector<FleetMap::SessionKey> unaligned = fleet.unaligned_sessions();
  ASSERT_EQ(unaligned.size(), 1u);
  EXPECT_EQ(unaligned[0].robot_id, "robot1");
  EXPECT_EQ(unaligned[0].session, 1u);
  const auto prior = fleet.last_pose_before(unaligned[0]);
  ASSERT_TRUE(prior);
  EXPECT_TRUE(prior->translation().isApprox(Eigen::Vector3d(4.1, 2, 1.2))) << "session 1's last keyframe, graph pose";
  EXPECT_FALSE(fleet.last_pose_before({"robot1", 0}));
  const std::vector<Keyframe> own = fleet.session_keyframes(unaligned[0]);
  ASSERT_EQ(own.size(), 2u);
  EXPECT_EQ(own[0].id, 1002u) << "after the first session's ids 0 and 1 and the gap for late ones";
  EXPECT_NEAR(own[1].T_odom_sensor.translation().x(), 0.9, 1e-12) << "the session's graph pose";

  EXPECT_THROW(fleet.set_session_frame("robot1", 2, Eigen::Isometry3d::Identity()), std::invalid_argument);
  EXPECT_THROW(fleet.set_session_frame("robot9", 1, Eigen::Isometry3d::Identity()), std::invalid_argument);
  const std::vector<Keyframe> released = fleet.set_session_frame("robot1", 1, planar_frame(20, 2, 1.2, 0.0));
  ASSERT_EQ(released.size(), 2u);
  EXPECT_EQ(released[1].id, 1003u);
  EXPECT_TRUE(released[1].T_odom_sensor.translation().isApprox(Eigen::Vector3d(20.9, 2, 1.2)));
  poses = fleet.poses();
  ASSERT_EQ(poses.size(), 4u);
  EXPECT_TRUE(poses[1].T_frame_body.translation().isApprox(Eigen::Vector3d(4.1, 2, 1.2))) << "unchanged";
  EXPECT_EQ(fleet.fleet_keyframes().size(), 4u);
  EXPECT_TRUE(fleet.unaligned_sessions().empty());
  EXPECT_TRUE(fleet.status()[0].frame_known);
  const auto people = fleet.people_in_fleet("robot1", {{1.0, 0.0}});
  ASSERT_TRUE(people);
  EXPECT_TRUE((*people)[0].isApprox(Eigen::Vector2d(21, 2))) << "in the current session's frame";
}

TEST(FleetMap, ALateKeyframeOfTheKilledRunJoinsItsOwnSessionWithItsOwnId) {
  FleetMap fleet(two_robots());
  fleet.add_keyframe("robot1", keyframe(0, 10, 0.0));
  fleet.add_keyframe("robot1", keyframe(1, 20, 1.0));
  EXPECT_TRUE(fleet.add_keyframe("robot1", keyframe(0, 40, 0.0)).empty()) << "the restarted run's first";
  // The killed run's keyframe 2 (stamp 30) arrives after it: session 1, its frame known, id 2.
  const std::vector<Keyframe> late = fleet.add_keyframe("robot1", keyframe(2, 30, 2.0));
  ASSERT_EQ(late.size(), 1u);
  EXPECT_EQ(late[0].id, 2u);
  EXPECT_TRUE(late[0].T_odom_sensor.translation().isApprox(Eigen::Vector3d(5, 2, 1.2)));
  // The new run's keyframe 2 gets an id of its own block.
  fleet.add_keyframe("robot1", keyframe(1, 50, 1.0));
  fleet.add_keyframe("robot1", keyframe(2, 60, 2.0));
  const std::vector<Keyframe> own = fleet.session_keyframes({"robot1", 1});
  ASSERT_EQ(own.size(), 3u);
  EXPECT_EQ(own[2].id, 1004u) << "1 (session 1's highest when it closed) + 1 + the gap + its id 2";
  EXPECT_EQ(fleet.status()[0].sessions, 2u);
  EXPECT_EQ(fleet.status()[0].keyframes, 3u);
  EXPECT_EQ(fleet.status()[0].held, 3u);
}

}  // namespace
}  // namespace semmap::fleet
