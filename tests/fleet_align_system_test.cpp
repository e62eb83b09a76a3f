// Run-time alignment in the fleet map (issue 10): robot2 is listed without a frame, so its
// keyframes are held until the fleet map's alignment thread finds its frame against the fleet
// map (robot1's keyframes, whose frame is configured). robot2 is simulated as robot index 2: the
// same route as robot1 from the same start (its own noise and people's detections), so its true
// frame is robot1's: (3, 2.775, 1.2) in the fleet frame, which the fleet map is not told. robot3,
// also without a frame, drives another building (two_halls): it cannot be aligned, which the fleet
// map must say, while robot1 and robot2 are merged as usual. Real processes over Fast DDS on the
// test's own domain.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <regex>
#include <string>

#include "process_harness.hpp"
#include "semmap/core/tum.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

std::string robot(const std::string& id, int index, const std::string& world_name) {
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + world_name + ".yaml";
  return "  - id: " + id + "\n"
         "    components:\n"
         "      - type: sim\n"
         "        params:\n"
         "          world: " + world + "\n"
         "          robot_index: " + std::to_string(index) + "\n"
         "          real_time_factor: 2\n"
         "          qos: lossless\n"
         "          wait_for_readers: 3\n"  // every odometry
         "          simulation: {duration_s: 20, lidar: {azimuth_step_deg: 0.4}}\n"
         "      - type: odometry\n"
         "        params: {wait_for_keyframe_readers: 4}\n"  // every pose graph and fleet_map
         "      - type: pose_graph\n";
}

TEST(FleetAlignSystem, ARobotWithoutAFrameIsAlignedAtRunTimeAndOneFromAnotherBuildingIsReported) {
  const std::string dir = make_temp_dir("fleet_align");
  write_file(dir + "/launch.yaml",
             "launch: {run_until_done: [robot1/sim, robot2/sim, robot3/sim], linger_s: 6}\n"
             "robots:\n" +
                 robot("robot1", 0, "coop_like") + robot("robot2", 2, "coop_like") + robot("robot3", 0, "two_halls") +
                 "  - id: fleet\n"
                 "    components:\n"
                 "      - type: fleet_map\n"
                 "        params:\n"
                 "          robots:\n"
                 "            - {id: robot1, T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2}, people_frame: fleet}\n"
                 // robot3 (another building, never aligned) listed before robot2: tried first,
                 // it must not keep robot2 from its turns.
                 "            - {id: robot3, people_frame: fleet}\n"  // frame unknown, another building
                 "            - {id: robot2, people_frame: fleet}\n"  // frame unknown
                 "          republish_scans: false\n"
                 "          align: {period_s: 2}\n"
                 "          out_dir: " + dir + "/fleet_map\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  ASSERT_EQ(launcher.wait(150s), 0) << launcher.log();
  const std::string log = launcher.log();
  std::smatch aligned;
  ASSERT_TRUE(std::regex_search(log, aligned, std::regex(R"(robot 'robot2' aligned to the fleet map: x ([-0-9.e]+) m, y ([-0-9.e]+) m, yaw ([-0-9.e]+) deg[^\n]*)")))
      << log;
  std::printf("%s\n", aligned.str().c_str());
  // The true frame is (3, 2.775) and yaw 0; what is left is the two robots' own drift where the
  // matches were (the fleet system test: 0.05 m RMS) and the registration's few centimetres.
  EXPECT_NEAR(std::stod(aligned[1]), 3.0, 0.15);
  EXPECT_NEAR(std::stod(aligned[2]), 2.775, 0.15);
  EXPECT_NEAR(std::stod(aligned[3]), 0.0, 0.5);
  EXPECT_EQ(log.find("of robot 'robot2' were held back"), std::string::npos) << "every keyframe of robot2 released\n" << log;
  // robot3 cannot be aligned: said on stop, with the count and why.
  std::smatch held;
  ASSERT_TRUE(std::regex_search(log, held, std::regex(R"(WARN  fleet/fleet_map: ([0-9]+) keyframe\(s\) of robot 'robot3' were held back: its frame in the fleet frame never became known \(last alignment: [^\n]+\))")))
      << log;
  std::printf("%s\n", held.str().c_str());
  EXPECT_GE(std::stoi(held[1]), 15) << "robot3 drove 20 m";
  EXPECT_EQ(log.find("robot 'robot3' aligned"), std::string::npos) << log;
  // The fleet's poses are robot1's and robot2's keyframes, all in the first aisle (y = 2.8).
  const Trajectory fleet_poses = read_tum(dir + "/fleet_map/poses.tum");
  EXPECT_GE(fleet_poses.size(), 30u) << log;
  for (const PoseStamped& p : fleet_poses) EXPECT_NEAR(p.T_frame_body.translation().y(), 2.8, 1.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
