// semmap occupancy as a user runs it: on the output of `semmap map` over the simulator's scans,
// against the simulator's true map; and what it says about bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <limits>
#include <regex>
#include <nlohmann/json.hpp>

#include "process_harness.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pcd.hpp"

namespace semmap::testing {
namespace {

namespace fs = std::filesystem;

// 45 s of the Coop-like route with people walking, mapped by `semmap map`; shared by the tests.
const std::string& mapped_simulation() {
  static const std::string dir = [] {
    const std::string d = make_temp_dir("occupancy_tool");
    const std::string world = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml";
    const ToolRun sim = run_semmap({"simulate", "--world", world, "--out", d + "/sim", "--duration", "45",
                                    "--azimuth-step", "0.8"}, d);
    EXPECT_EQ(sim.exit_code, 0) << sim.err;
    const ToolRun map = run_semmap({"map", "--scans", d + "/sim/robot1/scans", "--odometry",
                                    d + "/sim/robot1/odometry.tum", "--out", d + "/map"}, d);
    EXPECT_EQ(map.exit_code, 0) << map.err;
    return d;
  }();
  return dir;
}

TEST(OccupancyTool, MapsTheSimulatorsWarehouseAsItsTrueMapShowsIt) {
  const std::string& dir = mapped_simulation();
  ASSERT_TRUE(fs::exists(dir + "/map/keyframes/000000.pcd"));
  const ToolRun run = run_semmap({"occupancy", "--map-dir", dir + "/map", "--out", dir + "/occ", "--truth",
                                  dir + "/sim/ground_truth/map.yaml", "--align-to", dir + "/sim/robot1/poses.tum"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  for (const char* name : {"occupancy.yaml", "occupancy.pgm", "occupancy.png", "occupied_voxels.pcd", "occupancy.json",
                           "comparison.png"}) {
    EXPECT_TRUE(fs::exists(dir + "/occ/" + name)) << name;
  }
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir + "/occ/occupancy.json"));
  // The simulated lidar is mounted 1.2 m above the floor; the floor is estimated from the scans.
  EXPECT_NEAR(summary.at("sensor_height_m").get<double>(), 1.2, 0.03) << summary.dump(2);
  EXPECT_GT(summary.at("truth").at("compared_cells").get<std::size_t>(), 20000u);
  // Measured 99.4% (99.95% allowing one cell: a wall face on a cell boundary).
  EXPECT_GE(summary.at("truth").at("accuracy").get<double>(), 0.97) << summary.dump(2);
  EXPECT_GE(summary.at("truth").at("accuracy_within_one_cell").get<double>(), 0.995) << summary.dump(2);
  // The map_server pair reads back with the geometry the summary states.
  const OccupancyGrid grid = read_map_server_yaml(dir + "/occ/occupancy.yaml");
  EXPECT_EQ(grid.width, summary.at("grid").at("width").get<int>());
  EXPECT_EQ(grid.height, summary.at("grid").at("height").get<int>());
  EXPECT_DOUBLE_EQ(grid.resolution_m, 0.1);
  EXPECT_DOUBLE_EQ(grid.origin_x_m, summary.at("grid").at("origin_m").at(0).get<double>());
  std::size_t occupied = 0;
  for (auto c : grid.cells) occupied += c == OccupancyGrid::kOccupied;
  EXPECT_EQ(occupied, summary.at("grid").at("occupied_cells").get<std::size_t>());
  EXPECT_GT(read_pcd(dir + "/occ/occupied_voxels.pcd").size(), 1000u);
}

TEST(OccupancyTool, BandAndResolutionFlagsTakeEffect) {
  const std::string& dir = mapped_simulation();
  const ToolRun run = run_semmap({"occupancy", "--map-dir", dir + "/map", "--out", dir + "/occ_coarse", "--resolution",
                                  "0.2", "--h-min", "0.3", "--h-max", "1.5"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  const nlohmann::json summary = nlohmann::json::parse(read_file(dir + "/occ_coarse/occupancy.json"));
  EXPECT_DOUBLE_EQ(summary.at("resolution_m").get<double>(), 0.2);
  EXPECT_EQ(summary.at("band_m"), nlohmann::json({0.3, 1.5}));
  EXPECT_DOUBLE_EQ(read_map_server_yaml(dir + "/occ_coarse/occupancy.yaml").resolution_m, 0.2);
}

TEST(OccupancyTool, BadInputIsNamedAndExitsTwo) {
  const std::string& dir = mapped_simulation();
  ToolRun run = run_semmap({"occupancy", "--map-dir", dir + "/map", "--out", dir + "/bad", "--h-min", "2.5"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--h-min (2.5 m) must be below --h-max (2 m)"), std::string::npos) << run.err;

  run = run_semmap({"occupancy", "--map-dir", dir + "/map", "--out", dir + "/bad", "--resolution", "0.002"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  // The 2D grid's cell limit is met before the voxels' memory limit (max_memory_mb). The extent is
  // the mapped route's (~72 x 35 m), which moves by centimetres with the odometry's defaults.
  EXPECT_TRUE(std::regex_search(run.err, std::regex(R"(the keyframes span 7\d\.\d+ x 3\d\.\d+ m: \d{5} x \d{5} cells at )"
                                                    R"(resolution_m 0\.002 m, more than the limit max_grid_cells = 100000000)")))
      << run.err;

  run = run_semmap({"occupancy", "--map-dir", dir + "/sim", "--out", dir + "/bad"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(dir + "/sim/keyframes.tum: missing (not the output folder of semmap map?)"), std::string::npos)
      << run.err;

  // A copy of the map with one keyframe cloud gone, and one with NaN points.
  const std::string copy = dir + "/map_copy";
  fs::remove_all(copy);
  fs::copy(dir + "/map", copy, fs::copy_options::recursive);
  PointCloud cloud = read_pcd(copy + "/keyframes/000001.pcd");
  cloud.points[0].x() = std::numeric_limits<float>::quiet_NaN();
  cloud.points[1].z() = std::numeric_limits<float>::infinity();
  write_pcd(copy + "/keyframes/000001.pcd", cloud);
  run = run_semmap({"occupancy", "--map-dir", copy, "--out", dir + "/nan"}, dir);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find(copy + "/keyframes/000001.pcd: 2 point(s) with NaN or infinite coordinates, skipped"),
            std::string::npos)
      << run.err;
  EXPECT_EQ(nlohmann::json::parse(read_file(dir + "/nan/occupancy.json")).at("rays").at("not_finite").get<int>(), 2);

  fs::remove(copy + "/keyframes/000002.pcd");
  run = run_semmap({"occupancy", "--map-dir", copy, "--out", dir + "/bad"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find(copy + "/keyframes: holds "), std::string::npos) << run.err;
  EXPECT_NE(run.err.find("keyframe clouds but keyframes.tum has "), std::string::npos) << run.err;
}

}  // namespace
}  // namespace semmap::testing
