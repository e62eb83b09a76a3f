// A robot's pipeline killed mid-run rejoins the fleet (issue 10). The world launcher runs both
// simulated robots, robot2's pipeline, the fleet map and a recorder; robot1's odometry and pose
// graph run in a launcher of their own, which the test kills with SIGKILL and starts again. A
// robot stops when its pipeline dies (it has no localisation): robot1's simulator, its own process,
// is stopped with SIGSTOP meanwhile and continued once the new pipeline runs. The restarted
// odometry starts a new map frame and counts keyframe ids from 0: the fleet map must keep every
// robot1 pose it had merged and align the new session to the fleet map (near where robot1 was last
// seen), so that its keyframes join it near their true positions. Real processes over Fast DDS
// on the test's own domain.
#include <gtest/gtest.h>

#include <signal.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <regex>
#include <string>
#include <thread>

#include "process_harness.hpp"
#include "semmap/core/tum.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// The truth at a stamp: the fleet moves a stamp on by a few ns where another robot's keyframe
// holds it; the simulator stamps every 100 ms.
const Eigen::Vector3d* truth_at(const std::map<std::int64_t, Eigen::Vector3d>& truth, std::int64_t stamp_ns) {
  const auto it = truth.lower_bound(stamp_ns - 1000);
  if (it == truth.end() || std::abs(it->first - stamp_ns) > 1000) return nullptr;
  return &it->second;
}

std::map<std::int64_t, Eigen::Vector3d> positions(const Trajectory& t) {
  std::map<std::int64_t, Eigen::Vector3d> out;
  for (const PoseStamped& p : t) out[p.stamp_ns] = p.T_frame_body.translation();
  return out;
}

Trajectory read_tum_or_empty(const std::string& path) {
  try {
    return read_tum(path);
  } catch (const std::exception&) {
    return {};  // not written yet, or caught mid-write
  }
}

// robot1's poses among the fleet's: robot1 drives along y = 2.8, robot2 along y = 37.8.
std::map<std::int64_t, Eigen::Vector3d> robot1_part(const Trajectory& fleet) {
  std::map<std::int64_t, Eigen::Vector3d> out;
  for (const PoseStamped& p : fleet) {
    if (p.T_frame_body.translation().y() < 20.0) out[p.stamp_ns] = p.T_frame_body.translation();
  }
  return out;
}

const char* kRobot1Pipeline =
    "launch: {linger_s: 0}\n"
    "robots:\n"
    "  - id: robot1\n"
    "    components:\n"
    "      - type: odometry\n"
    "        params: {wait_for_keyframe_readers: 3}\n"  // its pose graph, the fleet map, the recorder
    "      - type: pose_graph\n";

TEST(FleetRejoin, AKilledRobotPipelineRestartsAndTheFleetMapKeepsAndRealignsIt) {
  const std::string dir = make_temp_dir("fleet_rejoin");
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml";
  // The scans go out as a stream (KEEP_LAST): a lossless writer would block on the killed
  // odometry (a reader of every robot's scans) until its lease ran out.
  write_file(dir + "/world.yaml",
             "launch: {run_until_done: [robot1/sim, robot2/sim], linger_s: 8}\n"
             "robots:\n"
             "  - id: robot1\n"
             "    components:\n"
             "      - type: sim\n"
             "        process: own\n"
             "        params:\n"
             "          world: " + world + "\n"
             "          robot_index: 0\n"
             "          real_time_factor: 2\n"
             "          qos: stream\n"
             "          wait_for_readers: 2\n"  // both odometries
             "          simulation: {duration_s: 44, lidar: {azimuth_step_deg: 0.4}}\n"
             "  - id: robot2\n"
             "    components:\n"
             "      - type: sim\n"
             "        params:\n"
             "          world: " + world + "\n"
             "          robot_index: 1\n"
             "          real_time_factor: 2\n"
             "          qos: stream\n"
             "          wait_for_readers: 2\n"
             "          simulation: {duration_s: 44, lidar: {azimuth_step_deg: 0.4}}\n"
             "      - type: odometry\n"
             "        params: {wait_for_keyframe_readers: 4}\n"  // both pose graphs, fleet map, recorder
             "      - type: pose_graph\n"
             "  - id: fleet\n"
             "    components:\n"
             "      - type: fleet_map\n"
             "        params:\n"
             "          robots:\n"
             "            - {id: robot1, T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2}, people_frame: fleet}\n"
             "            - {id: robot2, T_fleet_robotmap: {x_m: 3, y_m: 37.775, z_m: 1.2}, people_frame: fleet}\n"
             "          republish_scans: false\n"
             "          map_period_s: 2\n"
             "          align: {period_s: 2}\n"
             "          out_dir: " + dir + "/fleet_map\n"
             "      - type: recorder\n"
             "        params:\n"
             "          out_dir: " + dir + "/out\n"
             "          all_robots: true\n"
             "          topics: [{topic: semmap/ground_truth}, {topic: semmap/poses},\n"
             "                   {topic: semmap/keyframes, write_clouds: false}]\n");
  write_file(dir + "/robot1.yaml", kRobot1Pipeline);
  const int domain = unique_domain_id();
  LaunchedProcess world_launcher({launcher_path(), dir + "/world.yaml"}, domain, dir + "/world.log");
  auto robot1 = std::make_unique<LaunchedProcess>(std::vector<std::string>{launcher_path(), dir + "/robot1.yaml"}, domain,
                                                  dir + "/robot1.log");

  // Kill robot1's pipeline once the fleet holds 12 of its poses (about 12 m driven).
  const std::string fleet_poses_path = dir + "/out/fleet/poses.tum";
  ASSERT_TRUE(eventually([&] { return robot1_part(read_tum_or_empty(fleet_poses_path)).size() >= 12; }, 90s))
      << world_launcher.log() << robot1->log();
  std::smatch sim_pid;
  const std::string world_log = world_launcher.log();
  ASSERT_TRUE(std::regex_search(world_log, sim_pid, std::regex(R"(robot1/sim: process started \(pid (\d+)\))"))) << world_log;
  const pid_t robot1_sim = std::stoi(sim_pid[1]);
  ASSERT_EQ(kill(robot1_sim, SIGSTOP), 0);  // the robot halts
  robot1->signal(SIGKILL);
  ASSERT_EQ(robot1->wait(10s), -SIGKILL);
  // What the fleet had merged of robot1 when it died (a last pose may still be on its way: read
  // again after the fleet had a moment).
  std::this_thread::sleep_for(1s);
  const auto before = robot1_part(read_tum_or_empty(fleet_poses_path));
  const auto killed_at = std::chrono::steady_clock::now();
  robot1 = std::make_unique<LaunchedProcess>(std::vector<std::string>{launcher_path(), dir + "/robot1.yaml"}, domain,
                                             dir + "/robot1_restarted.log");
  const bool restarted = eventually([&] { return robot1->log().find("robot1/pose_graph: started") != std::string::npos; }, 30s);
  ASSERT_EQ(kill(robot1_sim, SIGCONT), 0);  // the robot drives on
  ASSERT_TRUE(restarted) << robot1->log();

  // Time to rejoin: until the fleet publishes a pose of the new session.
  const std::int64_t last_before = before.empty() ? 0 : before.rbegin()->first;
  const bool rejoined_in_time = eventually(
      [&] {
        const auto now = robot1_part(read_tum_or_empty(fleet_poses_path));
        return !now.empty() && now.rbegin()->first > last_before;
      },
      120s);
  const double rejoin_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - killed_at).count();
  EXPECT_TRUE(rejoined_in_time) << world_launcher.log();

  ASSERT_EQ(world_launcher.wait(150s), 0) << world_launcher.log() << robot1->log();
  robot1->signal(SIGINT);
  EXPECT_EQ(robot1->wait(20s), 0) << robot1->log();
  const std::string log = world_launcher.log();

  // The fleet map saw the restart and aligned the new session.
  std::smatch aligned;
  ASSERT_TRUE(std::regex_search(log, aligned, std::regex(R"(robot 'robot1' \(session 2\) aligned to the fleet map[^\n]*)")))
      << log;
  std::printf("%s\n", aligned.str().c_str());

  const auto truth = positions(read_tum(dir + "/out/robot1/ground_truth.tum"));
  const auto after = robot1_part(read_tum(dir + "/fleet_map/poses.tum"));
  // Nothing merged before the kill was lost, and it stayed where it was.
  std::size_t kept = 0;
  double moved_m = 0.0;
  for (const auto& [stamp, p] : before) {
    const auto it = after.find(stamp);
    if (it == after.end()) continue;
    ++kept;
    moved_m = std::max(moved_m, (it->second - p).norm());
  }
  EXPECT_EQ(kept, before.size()) << "robot1 poses merged before the kill and missing after";
  EXPECT_LT(moved_m, 0.05) << "the first session's poses are its last graph's: nothing moves them";

  // The new session joined: poses after the kill, each near its truth.
  std::size_t rejoined = 0;
  double sum_squared = 0.0, sum_squared_new = 0.0, worst_m = 0.0, worst_new_m = 0.0;
  for (const auto& [stamp, p] : after) {
    const Eigen::Vector3d* t = truth_at(truth, stamp);
    ASSERT_NE(t, nullptr) << "robot1 fleet pose at " << stamp << " ns has no truth";
    const double e = (p - *t).norm();
    worst_m = std::max(worst_m, e);
    sum_squared += e * e;
    if (before.empty() || stamp > before.rbegin()->first) {
      ++rejoined;
      sum_squared_new += e * e;
      worst_new_m = std::max(worst_new_m, e);
    }
  }
  // How far the robot was from its last merged keyframe when the new session began (the prior's
  // error before registration): from the truth at the two stamps.
  const auto first_after = after.upper_bound(last_before);
  if (!before.empty() && first_after != after.end()) {
    const Eigen::Vector3d* t0 = truth_at(truth, last_before);
    const Eigen::Vector3d* t1 = truth_at(truth, first_after->first);
    if (t0 && t1) {
      std::printf("the new session's first keyframe is %.2f m and %.1f s (simulated) after the last merged one\n",
                  (*t1 - *t0).norm(), static_cast<double>(first_after->first - last_before) * 1e-9);
    }
  }
  const double rms_m = std::sqrt(sum_squared / static_cast<double>(std::max<std::size_t>(1, after.size())));
  const double rms_new_m = std::sqrt(sum_squared_new / static_cast<double>(std::max<std::size_t>(1, rejoined)));
  std::printf("robot1 in the fleet: %zu poses before the kill, %zu of them kept; %zu after the restart, the first "
              "%.1f s after the kill; against the truth: all %zu RMS %.3f m, worst %.3f m; the new session's RMS "
              "%.3f m, worst %.3f m\n",
              before.size(), kept, rejoined, rejoin_s, after.size(), rms_m, worst_m, rms_new_m, worst_new_m);
  EXPECT_GE(rejoined, 8u) << "the restarted session's keyframes were released into the fleet map\n" << log;
  // The new session: the alignment's error (0.06 m in SessionAligner's restart test) plus its own
  // drift over ~25 m, worse with scans dropped on a loaded machine (the scans are a KEEP_LAST
  // stream here); measured 0.093 and 0.146 m RMS (0.13 / 0.18 m worst) beside a CI build. The
  // single-robot system test allows 0.2 m ATE after fitting; here nothing is fitted.
  EXPECT_LT(rms_new_m, 0.2);
  EXPECT_LT(worst_new_m, 0.35);
  EXPECT_LT(rms_m, 0.2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
