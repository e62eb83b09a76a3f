// The mapping components under the launcher: sim -> odometry -> pose_graph -> occupancy and
// shelves -> declutter -> storage (with flow from the simulated people), recorded, all real
// processes over Fast DDS on the test's own domain.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <sstream>
#include <string>
#include <vector>

#include "process_harness.hpp"
#include "semmap/core/g2o.hpp"
#include "semmap/core/map_keyframes.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/flow/cliff_map.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;
using namespace std::chrono_literals;

// The version column (the second) of each row of a recorder's map log.
std::vector<std::uint64_t> versions_of(const std::vector<std::string>& rows) {
  std::vector<std::uint64_t> versions;
  for (const std::string& row : rows) {
    std::istringstream fields(row);
    std::string stamp, version;
    std::getline(fields, stamp, ',');
    std::getline(fields, version, ',');
    versions.push_back(std::stoull(version));
  }
  return versions;
}

// Versions 1, 2, ... as recorded: KEEP_LAST 1 may drop a version the recorder was too slow for, so
// counting up from 1 (not necessarily by one).
void expect_versions_from_one(const std::vector<std::uint64_t>& versions, const std::string& what) {
  ASSERT_FALSE(versions.empty()) << what;
  EXPECT_EQ(versions.front(), 1u) << what;
  for (std::size_t i = 1; i < versions.size(); ++i) EXPECT_GT(versions[i], versions[i - 1]) << what << " row " << i;
}

TEST(MappingSystem, OdometryAndPoseGraphMapTheSimulatorsScans) {
  const std::string dir = make_temp_dir("mapping");
  const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml";
  const std::string site = std::string(SEMMAP_SOURCE_DIR) + "/config/sites/coop.yaml";
  write_file(dir + "/launch.yaml",
             "launch: {run_until_done: [robot1/sim], linger_s: 3}\n"
             "robots:\n"
             "  - id: robot1\n"
             "    components:\n"
             "      - type: sim\n"
             "        process: own\n"
             "        params:\n"
             "          world: " + world + "\n"
             "          real_time_factor: 2\n"
             "          wait_for_readers: 1\n"
             "          simulation: {duration_s: 20, lidar: {azimuth_step_deg: 0.4}}\n"
             "      - type: odometry\n"
             "        process: own\n"
             "        params: {wait_for_keyframe_readers: 3}\n"
             "      - type: pose_graph\n"
             "        params: {out_dir: " + dir + "/graph, map_period_s: 2}\n"
             "      - type: shelves\n"
             "        params: {site: " + site + ", period_s: 4, out_dir: " + dir + "/shelves}\n"
             "      - type: occupancy\n"
             "        params: {out_dir: " + dir + "/occupancy, publish_period_s: 0.5}\n"
             "      - type: declutter\n"
             "        params: {period_s: 1, out_dir: " + dir + "/declutter}\n"
             "      - type: flow\n"
             "        params: {period_s: 2, out_dir: " + dir + "/flow}\n"
             "      - type: storage\n"
             "        params: {period_s: 1, out_dir: " + dir + "/storage}\n"
             "      - type: recorder\n"
             "        params:\n"
             "          out_dir: " + dir + "/out\n"
             "          topics: [{topic: semmap/keyframes, write_clouds: false}, {topic: semmap/odometry},\n"
             "                   {topic: semmap/poses}, {topic: semmap/map_cloud}, {topic: semmap/ground_truth},\n"
             "                   {topic: semmap/occupancy}, {topic: semmap/pick_slots}, {topic: semmap/decluttered},\n"
             "                   {topic: semmap/flow}, {topic: semmap/storage}]\n"
             "      - type: report\n"
             "        params: {out_dir: " + dir + "/report, truth_world: " + world + ", align_to_ground_truth: true}\n");
  LaunchedProcess launcher({launcher_path(), dir + "/launch.yaml"}, unique_domain_id(), dir + "/launch.log");
  ASSERT_EQ(launcher.wait(150s), 0) << launcher.log();

  // 201 scans (0 to 20 s) at 20 scans/s, every one registered and published at scan rate. The
  // odometry stream is VOLATILE: the recorder's reader matches the odometry writer some scans
  // after the scans began (discovery order; CI runs lost 4 and 58), so the recording is a gapless
  // tail of the stream that ends at the last scan, and the node itself says it processed all 201.
  EXPECT_NE(launcher.log().find("robot1/odometry: stopped (201 scans"), std::string::npos) << launcher.log();
  const Trajectory odometry = read_tum(dir + "/out/robot1/odometry.tum");
  const Trajectory truth = read_tum(dir + "/out/robot1/ground_truth.tum");
  ASSERT_FALSE(truth.empty());
  ASSERT_GE(odometry.size(), 50u) << launcher.log();
  EXPECT_LE(odometry.size(), 201u);
  EXPECT_EQ(odometry.back().stamp_ns, truth.back().stamp_ns) << "the last scan's odometry was recorded";
  for (std::size_t i = 1; i < odometry.size(); ++i) {
    EXPECT_EQ(odometry[i].stamp_ns - odometry[i - 1].stamp_ns, 100'000'000) << "a gap after sample " << i - 1;
  }
  // Keyframes about every metre of the ~19 m driven; the pose graph's last poses hold them all.
  const Trajectory keyframes = read_tum(dir + "/out/robot1/keyframes.tum");
  EXPECT_GE(keyframes.size(), 15u);
  const Trajectory poses = read_tum(dir + "/out/robot1/poses.tum");
  EXPECT_EQ(poses.size(), keyframes.size());
  // The map cloud was published (map QoS) and recorded at least once.
  EXPECT_FALSE(csv_rows(dir + "/out/robot1/map_cloud/index.csv").empty());

  // The optimised keyframe poses follow the truth (map frame = first sensor pose; ATE aligns).
  const mapping::AbsoluteError ate = mapping::absolute_trajectory_error(poses, truth);
  EXPECT_EQ(ate.translation_m.count, poses.size());
  EXPECT_LT(ate.translation_m.rmse, 0.2) << "ATE of the pose graph's keyframes";

  // On stop the pose graph wrote its graph and map.
  const PoseGraph graph = read_g2o(dir + "/graph/graph.g2o");
  EXPECT_EQ(graph.vertices.size(), keyframes.size());
  EXPECT_GE(graph.edges.size(), keyframes.size() - 1);
  EXPECT_GT(read_pcd(dir + "/graph/map.pcd").size(), 1000u);
  EXPECT_EQ(read_map_keyframes(dir + "/graph").clouds.size(), keyframes.size());

  // The occupancy component published the grid (map QoS), versions counting up, the last one
  // over every keyframe; the recorder's copy is the grid the component wrote on stop.
  const std::vector<std::string> versions = csv_rows(dir + "/out/robot1/occupancy.csv");
  ASSERT_FALSE(versions.empty()) << launcher.log();
  EXPECT_NE(versions.back().find("," + std::to_string(keyframes.size()) + ","), std::string::npos) << versions.back();
  const OccupancyGrid published = read_map_server_yaml(dir + "/out/robot1/occupancy.yaml");
  const OccupancyGrid written = read_map_server_yaml(dir + "/occupancy/occupancy.yaml");
  EXPECT_EQ(published.width, written.width);
  EXPECT_EQ(published.height, written.height);
  EXPECT_TRUE(published.cells == written.cells);
  std::size_t occupied = 0, free = 0;
  for (auto c : published.cells) {
    occupied += c == OccupancyGrid::kOccupied;
    free += c == OccupancyGrid::kFree;
  }
  EXPECT_GT(occupied, 300u);
  EXPECT_GT(free, 10000u);

  // The shelves component published pick-slots (map QoS), versions counting up from 1; the
  // recorder's copy of the last is what the component wrote on stop, from the final map.
  const std::vector<std::string> slot_versions = csv_rows(dir + "/out/robot1/pick_slots.csv");
  ASSERT_FALSE(slot_versions.empty()) << launcher.log();
  EXPECT_NE(slot_versions.front().find(",1,\"coop\","), std::string::npos) << slot_versions.front();
  const std::vector<PickSlot> slots_recorded = read_pick_slots(dir + "/out/robot1/pick_slots.json");
  const std::vector<PickSlot> slots_on_stop = read_pick_slots(dir + "/shelves/slots.json");
  EXPECT_FALSE(slots_on_stop.empty()) << "the first aisle's racks give pick-slots\n" << launcher.log();
  ASSERT_EQ(slots_recorded.size(), slots_on_stop.size());
  for (std::size_t i = 0; i < slots_on_stop.size(); ++i) {
    EXPECT_EQ(slots_recorded[i].id, slots_on_stop[i].id);
    EXPECT_NEAR((slots_recorded[i].center_m - slots_on_stop[i].center_m).norm(), 0.0, 1e-6) << slots_on_stop[i].id;
  }
  EXPECT_TRUE(fs::exists(dir + "/shelves/slots.geojson"));

  // The declutter component decluttered the occupancy grids (semmap/decluttered) and wrote the
  // latest on stop: the coop_like hall is rectilinear, so two directions 90 deg apart (the map
  // frame is the first sensor pose, so not necessarily 0 and 90).
  const nlohmann::json rose = nlohmann::json::parse(read_file(dir + "/declutter/rose.json"));
  EXPECT_EQ(rose.at("status"), "ok") << rose.dump();
  ASSERT_GE(rose.at("directions_deg").size(), 2u) << rose.dump();
  const double apart = std::abs(rose.at("directions_deg")[0].get<double>() - rose.at("directions_deg")[1].get<double>());
  EXPECT_NEAR(apart, 90.0, 2.0) << rose.dump();
  EXPECT_LE(rose.at("removed_cells").get<std::size_t>(), rose.at("occupied_cells").get<std::size_t>());
  const OccupancyGrid decluttered = read_map_server_yaml(dir + "/declutter/decluttered.yaml");
  EXPECT_GT(decluttered.width, 0);
  EXPECT_TRUE(fs::exists(dir + "/declutter/removed.png"));
  EXPECT_NE(launcher.log().find("robot1/declutter"), std::string::npos) << launcher.log();
  EXPECT_GT(fs::file_size(dir + "/shelves/overlay.png"), 0u);

  // The recorder got the decluttered grids, versions from 1; its copy of the latest is the grid
  // the component wrote on stop.
  expect_versions_from_one(versions_of(csv_rows(dir + "/out/robot1/decluttered.csv")), "decluttered.csv");
  const OccupancyGrid decluttered_recorded = read_map_server_yaml(dir + "/out/robot1/decluttered.yaml");
  EXPECT_EQ(decluttered_recorded.width, decluttered.width);
  EXPECT_EQ(decluttered_recorded.height, decluttered.height);
  EXPECT_TRUE(decluttered_recorded.cells == decluttered.cells);

  // The storage component suggested regions on the decluttered map (published from version 1);
  // the recorder's copy of the latest holds the regions it wrote on stop.
  expect_versions_from_one(versions_of(csv_rows(dir + "/out/robot1/storage.csv")), "storage.csv");
  const nlohmann::json storage_recorded = nlohmann::json::parse(read_file(dir + "/out/robot1/storage.json"));
  const nlohmann::json storage_on_stop = nlohmann::json::parse(read_file(dir + "/storage/storage.json"));
  ASSERT_EQ(storage_recorded.at("regions").size(), storage_on_stop.at("regions").size()) << storage_on_stop.dump();
  for (std::size_t i = 0; i < storage_on_stop.at("regions").size(); ++i) {
    EXPECT_EQ(storage_recorded["regions"][i].at("id"), storage_on_stop["regions"][i].at("id"));
    EXPECT_NEAR(storage_recorded["regions"][i].at("area_m2").get<double>(),
                storage_on_stop["regions"][i].at("area_m2").get<double>(), 1e-9);
  }
  EXPECT_NEAR(storage_recorded.at("storage_area_m2").get<double>(), storage_on_stop.at("storage_area_m2").get<double>(),
              1e-9);
  EXPECT_TRUE(fs::exists(dir + "/storage/storage_mask.yaml"));
  EXPECT_TRUE(fs::exists(dir + "/storage/storage.png"));

  // Flow: 20 s along the first aisle may see few or no people, so only what is sure: the component
  // ran, and when it fitted a map with locations (cliff.csv on stop) the recorder has that map.
  EXPECT_NE(launcher.log().find("robot1/flow: started"), std::string::npos) << launcher.log();
  if (fs::exists(dir + "/out/robot1/flow.csv")) {
    expect_versions_from_one(versions_of(csv_rows(dir + "/out/robot1/flow.csv")), "flow.csv");
  }
  if (fs::exists(dir + "/flow/cliff.csv")) {
    const flow::CliffMap flow_on_stop = flow::read_cliff_csv(dir + "/flow/cliff.csv");
    const flow::CliffMap flow_recorded = flow::read_cliff_csv(dir + "/out/robot1/flow_cliff.csv");
    ASSERT_EQ(flow_recorded.locations.size(), flow_on_stop.locations.size());
    EXPECT_EQ(flow_recorded.component_count(), flow_on_stop.component_count());
    for (std::size_t i = 0; i < flow_on_stop.locations.size(); ++i) {
      EXPECT_NEAR((flow_recorded.locations[i].position_m - flow_on_stop.locations[i].position_m).norm(), 0.0, 1e-9);
      EXPECT_NEAR(flow_recorded.locations[i].p, flow_on_stop.locations[i].p, 1e-9);
    }
  }

  // The report component (last, so it stops after the others published) read the layers as a
  // fleet manager would: the same pick-slots and grid the components wrote on stop, an image per
  // layer, and, aligned to the ground truth, pick-slots that are real ones (a misaligned map
  // scores a precision near 0.15 here).
  const nlohmann::json report = nlohmann::json::parse(read_file(dir + "/report/summary.json"));
  EXPECT_EQ(report.at("layers").at("pick_slots").at("slots"), slots_on_stop.size()) << report.dump();
  EXPECT_EQ(report.at("layers").at("occupancy").at("width"), written.width);
  EXPECT_EQ(report.at("layers").at("occupancy").at("height"), written.height);
  EXPECT_EQ(report.at("layers").at("keyframes"), keyframes.size());
  EXPECT_GT(report.at("scores").at("pick_slots_seen").at("precision").get<double>(), 0.8) << report.dump();
  for (const std::string image : {"occupancy", "decluttered", "pick_slots", "storage"}) {
    EXPECT_TRUE(fs::exists(dir + "/report/" + image + ".png")) << image;
  }
  EXPECT_NE(launcher.log().find("robot1/report:   pick-slots"), std::string::npos) << launcher.log();
  fs::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
