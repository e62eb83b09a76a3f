// The fleet map under the launcher: two simulated robots (each sim -> odometry -> pose_graph under
// its own robot id) and the robot "fleet" (fleet_map -> occupancy, places), recorded, all real
// processes over Fast DDS on the test's own domain. The fleet's poses must hold both robots'
// keyframes in the fleet frame (the simulator's world frame, no alignment), and the fleet's
// occupancy grid must be published under robot_id "fleet".
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>

#include "process_harness.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/tum.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string robot(const std::string& id, int index, const std::string& world) {
  return "  - id: " + id + "\n"
         "    components:\n"
         "      - type: sim\n"
         "        params:\n"
         "          world: " + world + "\n"
         "          robot_index: " + std::to_string(index) + "\n"
         "          real_time_factor: 2\n"
         "          qos: lossless\n"
         "          wait_for_readers: 3\n"  // both odometries and the fleet's places
         "          simulation: {duration_s: 15, lidar: {azimuth_step_deg: 0.4}}\n"
         "      - type: odometry\n"
         "        process: own\n"
         "        params: {wait_for_keyframe_readers: 4}\n"  // both pose graphs, fleet_map, fleet occupancy
         "      - type: pose_graph\n";
}

// The ground-truth position at a fleet stamp: the fleet keeps a robot's stamp, moved on by at
// most a few ns where another robot's keyframe holds it; the simulator stamps every 100 ms.
std::optional<Eigen::Vector3d> truth_at(const std::map<std::int64_t, Eigen::Vector3d>& truth, std::int64_t stamp_ns) {
  const auto it = truth.lower_bound(stamp_ns - 1000);
  if (it == truth.end() || std::abs(it->first - stamp_ns) > 1000) return std::nullopt;
  return it->second;
}

std::map<std::int64_t, Eigen::Vector3d> positions(const Trajectory& t) {
  std::map<std::int64_t, Eigen::Vector3d> out;
  for (const PoseStamped& p : t) out[p.stamp_ns] = p.T_frame_body.translation();
  return out;
}

TEST(FleetSystem, TwoRobotsMergeIntoTheFleetFrameAndTheFleetsLayersArePublished) {
  const std::string dir = make_temp_dir("fleet");
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml";
  write_file(dir + "/launch.yaml",
             "launch: {run_until_done: [robot1/sim, robot2/sim], linger_s: 6}\n"
             "robots:\n" +
                 robot("robot1", 0, world) + robot("robot2", 1, world) +
                 "  - id: fleet\n"
                 "    components:\n"
                 "      - type: fleet_map\n"
                 "        params:\n"
                 "          robots:\n"
                 "            - {id: robot1, T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2}, people_frame: fleet}\n"
                 "            - {id: robot2, T_fleet_robotmap: {x_m: 3, y_m: 37.775, z_m: 1.2}, people_frame: fleet}\n"
                 "            - {id: robot3, T_fleet_robotmap: {x_m: 0, y_m: 0}}\n"  // listed, never runs
                 "          map_period_s: 2\n"
                 "          wait_for_keyframe_readers: 4\n"
                 "          out_dir: " + dir + "/fleet_map\n"
                 "      - type: occupancy\n"
                 "        params: {out_dir: " + dir + "/occupancy, publish_period_s: 0.5}\n"
                 "      - type: places\n"
                 "        params: {scan_every: 1, period_s: 2}\n"
                 "      - type: recorder\n"
                 "        params:\n"
                 "          out_dir: " + dir + "/out\n"
                 "          all_robots: true\n"
                 "          topics: [{topic: semmap/ground_truth}, {topic: semmap/poses}, {topic: semmap/occupancy},\n"
                 "                   {topic: semmap/map_cloud, write_clouds: false}, {topic: semmap/places},\n"
                 "                   {topic: semmap/people}]\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  ASSERT_EQ(launcher.wait(170s), 0) << launcher.log();
  const std::string log = launcher.log();

  // Every pose the fleet published is one of the two robots' keyframes, in the fleet frame: near
  // that robot's true position at its stamp, with no alignment. The frames are exact (a robot's
  // map frame is its first keyframe's pose, its true start), so what is left is each robot's own
  // drift over ~15 m: the single-robot system test allows 0.2 m ATE after alignment; here the run
  // of config/fleet_two_robots.yaml (40 s) gave 0.05 m RMS, 0.10 m at worst.
  const Trajectory fleet_poses = read_tum(dir + "/out/fleet/poses.tum");
  const auto truth1 = positions(read_tum(dir + "/out/robot1/ground_truth.tum"));
  const auto truth2 = positions(read_tum(dir + "/out/robot2/ground_truth.tum"));
  const Trajectory robot1_poses = read_tum(dir + "/out/robot1/poses.tum");
  const Trajectory robot2_poses = read_tum(dir + "/out/robot2/poses.tum");
  ASSERT_GE(robot1_poses.size(), 10u) << "a keyframe about every metre of ~14 m driven\n" << log;
  ASSERT_GE(robot2_poses.size(), 10u) << log;
  EXPECT_EQ(fleet_poses.size(), robot1_poses.size() + robot2_poses.size()) << "every keyframe of both, no other\n" << log;
  std::size_t of_robot1 = 0, of_robot2 = 0;
  double sum_squared = 0.0, worst = 0.0;
  for (const PoseStamped& pose : fleet_poses) {
    const Eigen::Vector3d p = pose.T_frame_body.translation();
    const auto t1 = truth_at(truth1, pose.stamp_ns);
    const auto t2 = truth_at(truth2, pose.stamp_ns);
    ASSERT_TRUE(t1 || t2) << "fleet pose at " << pose.stamp_ns << " ns has no robot's stamp";
    // The robots drive 35 m apart (y = 2.8 and 37.8): the nearer truth is the robot's own.
    const double e1 = t1 ? (p - *t1).norm() : INFINITY;
    const double e2 = t2 ? (p - *t2).norm() : INFINITY;
    (e1 < e2 ? of_robot1 : of_robot2)++;
    const double e = std::min(e1, e2);
    sum_squared += e * e;
    worst = std::max(worst, e);
  }
  EXPECT_EQ(of_robot1, robot1_poses.size());
  EXPECT_EQ(of_robot2, robot2_poses.size());
  EXPECT_LT(std::sqrt(sum_squared / static_cast<double>(fleet_poses.size())), 0.15) << "RMS error in the fleet frame";
  EXPECT_LT(worst, 0.3) << "worst keyframe in the fleet frame";
  // The fleet map wrote the same poses on stop.
  EXPECT_EQ(read_tum(dir + "/fleet_map/poses.tum").size(), fleet_poses.size());
  EXPECT_TRUE(fs::exists(dir + "/fleet_map/map.pcd"));
  EXPECT_FALSE(csv_rows(dir + "/out/fleet/map_cloud/index.csv").empty()) << "the merged cloud was published";

  // The robot listed but never running is reported; the others kept working.
  EXPECT_NE(log.find("robot3: never seen"), std::string::npos) << log;
  EXPECT_NE(log.find("robot 'robot3' never published anything the fleet map reads"), std::string::npos) << log;

  // The fleet's occupancy grid was published under robot_id "fleet" (the recorder files each
  // robot's samples under its id) and the latest is what the component wrote on stop. It spans
  // both robots' aisles, 35 m apart.
  const OccupancyGrid published = read_map_server_yaml(dir + "/out/fleet/occupancy.yaml");
  const OccupancyGrid written = read_map_server_yaml(dir + "/occupancy/occupancy.yaml");
  EXPECT_EQ(published.width, written.width);
  EXPECT_EQ(published.height, written.height);
  EXPECT_TRUE(published.cells == written.cells);
  EXPECT_NEAR(published.origin_x_m, written.origin_x_m, 1e-9);
  EXPECT_NEAR(published.origin_y_m, written.origin_y_m, 1e-9);
  EXPECT_GT(published.height * published.resolution_m, 35.0) << "both aisles in one grid";
  EXPECT_LT(published.origin_y_m, 2.775) << "robot1's aisle inside";
  EXPECT_GT(published.origin_y_m + published.height * published.resolution_m, 37.775) << "robot2's aisle inside";
  EXPECT_FALSE(fs::exists(dir + "/out/robot1/occupancy.yaml")) << "no robot ran an occupancy of its own";

  // The fleet's people: one time-ordered stream (the flow tracker drops a scan not newer than the
  // last), each detection one of a robot's at that stamp (the sim's are in the world frame, the
  // fleet frame: passed on; the recorder prints 6 decimals).
  std::multimap<std::int64_t, Eigen::Vector2d> robot_people;
  for (const std::string id : {"robot1", "robot2"}) {
    for (const std::string& row : csv_rows(dir + "/out/" + id + "/people.csv")) {
      double x = 0, y = 0, c = 0;
      long long stamp = 0;
      ASSERT_EQ(std::sscanf(row.c_str(), "%lld,%lf,%lf,%lf", &stamp, &x, &y, &c), 4) << row;
      robot_people.emplace(stamp, Eigen::Vector2d(x, y));
    }
  }
  const std::vector<std::string> fleet_people = csv_rows(dir + "/out/fleet/people.csv");
  ASSERT_GT(fleet_people.size(), 20u) << "8 walkers in the warehouse over 15 s";
  long long previous = 0;
  std::size_t matched = 0;
  for (const std::string& row : fleet_people) {
    double x = 0, y = 0, c = 0;
    long long stamp = 0;
    ASSERT_EQ(std::sscanf(row.c_str(), "%lld,%lf,%lf,%lf", &stamp, &x, &y, &c), 4) << row;
    EXPECT_GE(stamp, previous) << "fleet people out of stamp order";
    previous = stamp;
    const auto [first, last] = robot_people.equal_range(stamp);
    matched += std::any_of(first, last, [&](const auto& p) { return (p.second - Eigen::Vector2d(x, y)).norm() < 1e-5; });
  }
  // The recorder's VOLATILE people readers may match the robots' writers a few scans late.
  EXPECT_GE(static_cast<double>(matched), 0.95 * static_cast<double>(fleet_people.size()));

  // places ran on the fleet's keyframe clouds (semmap/scans of "fleet").
  EXPECT_TRUE(fs::exists(dir + "/out/fleet/places.json")) << log;
  fs::remove_all(dir);
}

TEST(FleetSystem, ARobotListedTwiceInTheFleetMapIsAConfigError) {
  const std::string dir = make_temp_dir("fleet_bad");
  write_file(dir + "/launch.yaml",
             "robots:\n"
             "  - id: fleet\n"
             "    components:\n"
             "      - type: fleet_map\n"
             "        params:\n"
             "          robots: [{id: robot1}, {id: robot1}]\n");
  LaunchedProcess check({launcher_path(), "--check", dir + "/launch.yaml"}, unique_domain_id(), dir + "/check.log");
  EXPECT_EQ(check.wait(20s), 2);
  EXPECT_NE(check.log().find("launch.yaml:6: robots[0].components[0].params.robots[1].id: robot 'robot1' is listed twice"),
            std::string::npos)
      << check.log();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
