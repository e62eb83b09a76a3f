// Interoperability with a second DDS implementation: semmap (Fast DDS 2.9) maps a simulated run,
// and a fleet manager built on Cyclone DDS 0.10 (tests/interop/cyclone_client.cpp, types compiled
// by Cyclone's idlc from the same idl/) joins late and reads the maps. Real processes over real
// DDS on the test's own domain, Cyclone confined to loopback (config/dds/cyclone_local.xml).
//
// What a late joiner must get is what semmap's components hold at the end: the occupancy grid
// cell for cell as the occupancy component wrote it to its out_dir on stop, the pick-slots as
// the shelves component wrote slots.json, at the versions the launcher reports on stop.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <csignal>
#include <filesystem>
#include <iostream>
#include <optional>
#include <regex>
#include <string>
#include <vector>

#include "process_harness.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pick_slots.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

#ifdef SEMMAP_HAVE_CYCLONE

// The instance the client collects: the fleet map (robot_id "fleet"), as a fleet manager reads it,
// built by fleet_map from one simulated robot's pipeline (kPipelineRobot).
const std::string kRobotId = "fleet";
const std::string kPipelineRobot = "robot1";

std::string client_path(const std::string& variant = "") {
  return std::string(SEMMAP_BINARY_DIR) + "/bin/semmap_cyclone_client" + variant;
}

// A short simulated run whose map topics are final when the simulator is done: the fleet map
// publishes its merged cloud after every change (map_period_s 0), shelves and occupancy publish
// every change (period 0), so nothing is left to publish on stop and what a component writes on stop
// is its last published sample. run_until_done + linger bounds the run if the test dies.
std::string write_launch_config(const std::string& dir) {
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml";
  const std::string site = std::string(SEMMAP_SOURCE_DIR) + "/config/sites/coop.yaml";
  write_file(dir + "/launch.yaml",
             "launch: {run_until_done: [" + kPipelineRobot + "/sim], linger_s: 60}\n"
             "robots:\n"
             "  - id: " + kPipelineRobot + "\n"
             "    components:\n"
             "      - type: sim\n"
             "        process: own\n"
             "        params:\n"
             "          world: " + world + "\n"
             "          real_time_factor: 2\n"
             "          wait_for_readers: 1\n"
             "          simulation: {duration_s: 12, lidar: {azimuth_step_deg: 0.4}}\n"
             "      - type: odometry\n"
             "        process: own\n"
             "        params: {wait_for_keyframe_readers: 3}\n"  // its pose graph, fleet_map, the fleet's occupancy
             "      - type: pose_graph\n"
             "  - id: " + kRobotId + "\n"
             "    components:\n"
             "      - type: fleet_map\n"
             "        params:\n"
             "          robots: [{id: " + kPipelineRobot + ", T_fleet_robotmap: {x_m: 3, y_m: 2.775, z_m: 1.2}, people_frame: fleet}]\n"
             "          map_period_s: 0\n"  // the merged cloud after every change
             "          republish_scans: false\n"
             "          wait_for_keyframe_readers: 3\n"  // its own reader, the fleet's occupancy, robot1's pose graph
             "      - type: shelves\n"
             "        params: {site: " + site + ", period_s: 0, out_dir: " + dir + "/shelves}\n"
             "      - type: occupancy\n"
             "        params: {out_dir: " + dir + "/occupancy, publish_period_s: 0}\n");
  return dir + "/launch.yaml";
}

// The number after `label` in the launcher's stop summary of `component`, e.g. "grid v10".
std::optional<unsigned long> stop_figure(const std::string& log, const std::string& robot, const std::string& component,
                                        const std::string& label) {
  const std::regex pattern("summary: " + robot + "/" + component + " stopped: [^\\n]*?" + label + "([0-9]+)");
  std::smatch match;
  if (!std::regex_search(log, match, pattern)) return std::nullopt;
  return std::stoul(match[1]);
}

// Waits for the simulator's end, then until the launcher's log has been still for 3 s: the
// shelves component logs every detection and the occupancy component every rebuild, so by then
// the last keyframe's map and detection are out (or the client's quiet_s catches the tail).
bool wait_until_mapped(LaunchedProcess& semmap) {
  if (!eventually([&] { return semmap.log().find(kPipelineRobot + "/sim: done") != std::string::npos; }, 90s)) return false;
  std::string seen = semmap.log();
  auto still_since = std::chrono::steady_clock::now();
  return eventually(
      [&] {
        const std::string now = semmap.log();
        if (now != seen) {
          seen = now;
          still_since = std::chrono::steady_clock::now();
        }
        return std::chrono::steady_clock::now() - still_since >= 3s;
      },
      30s);
}

nlohmann::json read_summary(const std::string& dir) { return nlohmann::json::parse(read_file(dir + "/summary.json")); }

TEST(InteropCyclone, LateCycloneClientGetsTheFinalMapsAtOnce) {
  const std::string dir = make_temp_dir("interop");
  const int domain = unique_domain_id();
  LaunchedProcess semmap({launcher_path(), write_launch_config(dir)}, domain, dir + "/launch.log");
  // Late: every scan has been published and mapped before the client exists.
  ASSERT_TRUE(wait_until_mapped(semmap)) << semmap.log();

  // quiet_s 2: the tail of the pipeline (the last keyframes' pose, map and detection) may still
  // land in the first moments; the client keeps the newest.
  LaunchedProcess client({client_path(), "--robot-id", kRobotId, "--topics", "semmap/occupancy,semmap/pick_slots",
                          "--timeout-s", "20", "--quiet-s", "2", "--out-dir", dir + "/client"},
                         domain, dir + "/client.log");
  ASSERT_EQ(client.wait(40s), 0) << client.log() << semmap.log();
  semmap.signal(SIGINT);
  ASSERT_EQ(semmap.wait(60s), 0) << semmap.log();

  const nlohmann::json summary = read_summary(dir + "/client");
  const nlohmann::json& occupancy = summary.at("topics").at("semmap/occupancy");
  const nlohmann::json& slots = summary.at("topics").at("semmap/pick_slots");
  // At once: a TRANSIENT_LOCAL writer hands its latest sample to a matching late reader as soon
  // as discovery is through. Measured 0.09 to 3.1 s, evenly spread: Cyclone learns of semmap's
  // participants at their next periodic announcement (Fast DDS's default period, 3 s); 6 s adds
  // as much again for a loaded 2-core machine.
  EXPECT_LT(occupancy.at("first_sample_s").get<double>(), 6.0) << summary.dump(1);
  EXPECT_LT(slots.at("first_sample_s").get<double>(), 6.0) << summary.dump(1);
  EXPECT_EQ(occupancy.at("matched_writers"), 1) << summary.dump(1);
  EXPECT_EQ(occupancy.at("type_name"), "semmap::msg::OccupancyGrid");

  // The figure docs/fleet.md quotes: how soon the late joiner had each map, from how many samples.
  std::cout << "late Cyclone client: occupancy v" << occupancy.at("latest").at("version") << " ("
            << occupancy.at("latest").at("width") << " x " << occupancy.at("latest").at("height") << " cells) after "
            << occupancy.at("first_sample_s") << " s, " << occupancy.at("samples") << " sample(s); pick-slots v"
            << slots.at("latest").at("version") << " (" << slots.at("latest").at("slots") << " slots) after "
            << slots.at("first_sample_s") << " s, " << slots.at("samples") << " sample(s)\n";

  // The versions the components ended with.
  const auto grid_version = stop_figure(semmap.log(), kRobotId, "occupancy", "grid v");
  const auto slots_version = stop_figure(semmap.log(), kRobotId, "shelves", "pick-slots, v");
  ASSERT_TRUE(grid_version && slots_version) << semmap.log();
  EXPECT_EQ(occupancy.at("latest").at("version").get<unsigned long>(), *grid_version) << summary.dump(1);
  EXPECT_EQ(slots.at("latest").at("version").get<unsigned long>(), *slots_version) << summary.dump(1);
  // The fleet's grid is over every keyframe of robot1's pose graph.
  const auto keyframes = stop_figure(semmap.log(), kPipelineRobot, "pose_graph", "");
  ASSERT_TRUE(keyframes) << semmap.log();
  EXPECT_EQ(occupancy.at("latest").at("keyframes").get<unsigned long>(), *keyframes) << summary.dump(1);
  EXPECT_EQ(occupancy.at("latest").at("robot_id"), kRobotId);

  // The grid, cell for cell, as the occupancy component wrote it on stop (both through semmap's
  // map_server writer, so cells compare as {-1, 0, 100}).
  const OccupancyGrid received = read_map_server_yaml(dir + "/client/occupancy.yaml");
  const OccupancyGrid written = read_map_server_yaml(dir + "/occupancy/occupancy.yaml");
  ASSERT_EQ(received.width, written.width);
  ASSERT_EQ(received.height, written.height);
  EXPECT_EQ(received.resolution_m, written.resolution_m);
  EXPECT_EQ(received.origin_x_m, written.origin_x_m);
  EXPECT_EQ(received.origin_y_m, written.origin_y_m);
  EXPECT_NEAR(received.origin_yaw_rad, written.origin_yaw_rad, 1e-12);  // through a quaternion and back
  std::size_t differing = 0, occupied = 0;
  for (std::size_t i = 0; i < written.cells.size(); ++i) {
    differing += received.cells[i] != written.cells[i];
    occupied += written.cells[i] == OccupancyGrid::kOccupied;
  }
  EXPECT_EQ(differing, 0u) << "of " << written.cells.size() << " cells";
  EXPECT_GT(occupied, 100u) << "the grid holds the first aisle's racks and walls";

  // The pick-slots, slot for slot, as the shelves component wrote slots.json on stop.
  const std::vector<PickSlot> received_slots = read_pick_slots(dir + "/client/slots.json");
  const std::vector<PickSlot> written_slots = read_pick_slots(dir + "/shelves/slots.json");
  ASSERT_FALSE(written_slots.empty()) << semmap.log();
  ASSERT_EQ(received_slots.size(), written_slots.size());
  for (std::size_t i = 0; i < written_slots.size(); ++i) {
    EXPECT_EQ(received_slots[i].id, written_slots[i].id);
    EXPECT_EQ(received_slots[i].rack, written_slots[i].rack);
    EXPECT_EQ(received_slots[i].side, written_slots[i].side);
    // slots.json holds the shortest exact decimal form of each double: equal, not near.
    EXPECT_EQ(received_slots[i].center_m, written_slots[i].center_m) << written_slots[i].id;
    EXPECT_EQ(received_slots[i].yaw_rad, written_slots[i].yaw_rad) << written_slots[i].id;
    EXPECT_EQ(received_slots[i].score, written_slots[i].score) << written_slots[i].id;
  }
  fs::remove_all(dir);
}

// Fleet managers built against another version of the IDL (tests/interop/idl_v2: one field more
// in OccupancyGrid, same type name; tests/interop/idl_renamed: the type renamed) are told why they
// get no occupancy grid, still get the topics whose IDL did not change, and semmap neither
// notices nor stops serving a current client meanwhile.
TEST(InteropCyclone, ClientOnAnotherIdlVersionIsToldWhyAndTheFleetKeepsWorking) {
  const std::string dir = make_temp_dir("interop_v2");
  const int domain = unique_domain_id();
  LaunchedProcess semmap({launcher_path(), write_launch_config(dir)}, domain, dir + "/launch.log");
  ASSERT_TRUE(wait_until_mapped(semmap)) << semmap.log();

  const std::vector<std::string> topics = {"--robot-id", kRobotId, "--topics", "semmap/occupancy,semmap/pick_slots"};
  std::vector<std::string> old_args = {client_path("_v2")};
  old_args.insert(old_args.end(), topics.begin(), topics.end());
  for (const char* a : {"--timeout-s", "6", "--quiet-s", "0.5", "--out-dir"}) old_args.push_back(a);
  old_args.push_back(dir + "/client_v2");
  std::vector<std::string> current_args = {client_path()};
  current_args.insert(current_args.end(), topics.begin(), topics.end());
  for (const char* a : {"--timeout-s", "20", "--quiet-s", "0.5", "--out-dir"}) current_args.push_back(a);
  current_args.push_back(dir + "/client");
  std::vector<std::string> renamed_args = old_args;
  renamed_args[0] = client_path("_renamed");
  renamed_args.back() = dir + "/client_renamed";
  LaunchedProcess old_client(old_args, domain, dir + "/client_v2.log");
  LaunchedProcess renamed_client(renamed_args, domain, dir + "/client_renamed.log");
  LaunchedProcess current_client(current_args, domain, dir + "/client.log");

  // Exit 3: a type mismatch; the message names the topic, the type and the likely cause.
  EXPECT_EQ(old_client.wait(30s), 3) << old_client.log();
  const std::string old_log = old_client.log();
  EXPECT_NE(old_log.find("semmap/occupancy: nothing from " + kRobotId), std::string::npos) << old_log;
  EXPECT_NE(old_log.find("another IDL version"), std::string::npos) << old_log;
  // Cyclone's own warning: the sample was dropped as undeserialisable, not misread.
  EXPECT_NE(old_log.find("deserialization semmap/occupancy/semmap::msg::OccupancyGrid failed"), std::string::npos)
      << old_log;
  const nlohmann::json old_summary = read_summary(dir + "/client_v2");
  EXPECT_EQ(old_summary.at("complete"), false);
  EXPECT_EQ(old_summary.at("topics").at("semmap/occupancy").at("samples"), 0);
  EXPECT_GE(old_summary.at("topics").at("semmap/occupancy").at("matched_writers"), 1);
  EXPECT_GE(old_summary.at("topics").at("semmap/occupancy").at("undeserialisable_samples"), 1);
  EXPECT_FALSE(fs::exists(dir + "/client_v2/occupancy.yaml")) << "nothing misread was written";
  // The unchanged type still arrives for the old client.
  EXPECT_TRUE(old_summary.at("topics").at("semmap/pick_slots").contains("first_sample_s")) << old_summary.dump(1);

  // A renamed type: no match at all; the client finds the writer in discovery and names both types.
  EXPECT_EQ(renamed_client.wait(30s), 3) << renamed_client.log();
  const std::string renamed_log = renamed_client.log();
  EXPECT_NE(renamed_log.find("semmap/occupancy: a writer publishes type 'semmap::msg::OccupancyGrid', this client "
                             "reads 'semmap::msg::OccupancyGridV2': they cannot match"),
            std::string::npos)
      << renamed_log;
  const nlohmann::json renamed_summary = read_summary(dir + "/client_renamed");
  EXPECT_EQ(renamed_summary.at("topics").at("semmap/occupancy").at("matched_writers"), 0);
  EXPECT_NE(renamed_summary.at("topics").at("semmap/occupancy").at("problem").get<std::string>().find("IDL mismatch"),
            std::string::npos)
      << renamed_summary.dump(1);
  EXPECT_TRUE(renamed_summary.at("topics").at("semmap/pick_slots").contains("first_sample_s"));

  // The rest keeps working: semmap still runs and the current client got everything.
  EXPECT_TRUE(semmap.running()) << semmap.log();
  ASSERT_EQ(current_client.wait(40s), 0) << current_client.log();
  const nlohmann::json summary = read_summary(dir + "/client");
  EXPECT_EQ(summary.at("complete"), true);
  EXPECT_TRUE(fs::exists(dir + "/client/occupancy.yaml"));
  semmap.signal(SIGINT);
  EXPECT_EQ(semmap.wait(60s), 0) << semmap.log();
  EXPECT_EQ(semmap.log().find(" ERROR "), std::string::npos) << semmap.log();
  fs::remove_all(dir);
}

#else

TEST(InteropCyclone, SkippedWithoutCycloneDds) {
  GTEST_SKIP() << "Cyclone DDS was not found when CMake configured this build: install cyclonedds-dev and "
                  "cyclonedds-tools (scripts/setup.sh does) and re-run cmake to build semmap_cyclone_client";
}

#endif

}  // namespace
}  // namespace semmap::testing
