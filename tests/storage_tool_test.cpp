// semmap storage as a user runs it: a decluttered hall, a flow map with a walked corridor and a
// pick-slot in, storage regions, mask and image out; and what it says about bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "process_harness.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pick_slots.hpp"

namespace semmap::testing {
namespace {

using nlohmann::json;

// A 20 x 12 m hall at 0.1 m, walls all round, free inside; origin (1, -2).
OccupancyGrid hall() {
  OccupancyGrid g;
  g.width = 200;
  g.height = 120;
  g.resolution_m = 0.1;
  g.origin_x_m = 1;
  g.origin_y_m = -2;
  g.cells.assign(200 * 120, OccupancyGrid::kFree);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1) g.at(x, y) = OccupancyGrid::kOccupied;
    }
  }
  return g;
}

// People walk along y = 4 (map frame) from x = 1 to 21: 1 m CLiFF locations, one component each.
std::string corridor_cliff_csv() {
  std::string csv;
  for (double x = 1.5; x < 21; x += 1.0) {
    csv += std::to_string(x) + ",4.0,0.0,1.2,0.01,0,0,0.01,1,1,1\n";
  }
  return csv;
}

TEST(StorageTool, WritesRegionsOffTheWalkedCorridorAndThePickAisle) {
  const std::string dir = make_temp_dir("storage_tool");
  write_map_server(dir + "/decluttered.yaml", hall());
  write_file(dir + "/cliff.csv", corridor_cliff_csv());
  PickSlot slot;
  slot.id = "A-left-00-0";
  slot.rack = "A";
  slot.side = "left";
  slot.center_m = {6.0, -0.5, 0.0};
  write_pick_slots(dir + "/slots.json", {slot});

  const ToolRun run = run_semmap({"storage", "--map", dir + "/decluttered.yaml", "--flow", dir + "/cliff.csv", "--slots",
                                  dir + "/slots.json", "--out", dir + "/out"},
                                 dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("storage regions"), std::string::npos) << run.out;
  EXPECT_NE(run.out.find("busy"), std::string::npos) << run.out;

  const json j = json::parse(read_file(dir + "/out/storage.json"));
  EXPECT_TRUE(j.at("used_flow").get<bool>());
  // The corridor splits the hall into a south and a north part, and the slot's aisle the south
  // part into a west and an east region.
  ASSERT_EQ(j.at("regions").size(), 3u) << j.dump();
  EXPECT_EQ(j.at("busy_locations").size(), 20u);
  const OccupancyGrid mask = read_map_server_yaml(dir + "/out/storage_mask.yaml");
  ASSERT_EQ(mask.width, 200);
  ASSERT_EQ(mask.height, 120);
  std::size_t storage_cells = 0;
  for (int y = 0; y < mask.height; ++y) {
    for (int x = 0; x < mask.width; ++x) {
      if (mask.at(x, y) != OccupancyGrid::kOccupied) continue;
      ++storage_cells;
      const Eigen::Vector2d c = mask.cell_centre_m(x, y);
      // Off the busy band (y 3.5..4.5) by the clearance, and off the slot's aisle.
      EXPECT_GT(std::abs(c.y() - 4.0), 0.5 + 0.5 - 0.06) << c.transpose();
      EXPECT_FALSE(std::abs(c.x() - 6.0) <= 2.4 && std::abs(c.y() + 0.5) <= 2.6) << c.transpose();
    }
  }
  EXPECT_NEAR(storage_cells * 0.01, j.at("storage_area_m2").get<double>(), 1e-6);
  EXPECT_TRUE(std::filesystem::exists(dir + "/out/storage.geojson"));
  EXPECT_GT(std::filesystem::file_size(dir + "/out/storage.png"), 0u);

  // Without flow data it says so and uses traversability alone: one region.
  const ToolRun alone = run_semmap({"storage", "--map", dir + "/decluttered.yaml", "--out", dir + "/alone"}, dir);
  ASSERT_EQ(alone.exit_code, 0) << alone.err;
  EXPECT_NE(alone.err.find("no flow data"), std::string::npos) << alone.err;
  EXPECT_EQ(json::parse(read_file(dir + "/alone/storage.json")).at("regions").size(), 1u);
  std::filesystem::remove_all(dir);
}

TEST(StorageTool, BadInputGetsAClearMessage) {
  const std::string dir = make_temp_dir("storage_bad");
  write_map_server(dir + "/map.yaml", hall());
  OccupancyGrid unknown = hall();
  for (auto& c : unknown.cells) c = OccupancyGrid::kUnknown;
  write_map_server(dir + "/unknown.yaml", unknown);
  write_file(dir + "/bad.csv", "1,2,3\n");

  const ToolRun missing = run_semmap({"storage", "--map", dir + "/gone.yaml", "--out", dir + "/o"}, dir);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_NE(missing.err.find("gone.yaml"), std::string::npos) << missing.err;

  const ToolRun percent = run_semmap({"storage", "--map", dir + "/map.yaml", "--busy-percent", "150", "--out", dir + "/o"}, dir);
  EXPECT_EQ(percent.exit_code, 2);
  EXPECT_NE(percent.err.find("--busy-percent"), std::string::npos) << percent.err;

  const ToolRun clearance = run_semmap({"storage", "--map", dir + "/map.yaml", "--clearance", "-1", "--out", dir + "/o"}, dir);
  EXPECT_EQ(clearance.exit_code, 2);
  EXPECT_NE(clearance.err.find("--clearance"), std::string::npos) << clearance.err;

  const ToolRun flow = run_semmap({"storage", "--map", dir + "/map.yaml", "--flow", dir + "/bad.csv", "--out", dir + "/o"}, dir);
  EXPECT_EQ(flow.exit_code, 2);
  EXPECT_NE(flow.err.find("bad.csv:1"), std::string::npos) << flow.err;

  const ToolRun none = run_semmap({"storage", "--map", dir + "/unknown.yaml", "--out", dir + "/u"}, dir);
  EXPECT_EQ(none.exit_code, 0) << none.err;  // a well-defined answer: no storage, and why
  EXPECT_NE(none.err.find("no free cell"), std::string::npos) << none.err;
  EXPECT_EQ(json::parse(read_file(dir + "/u/storage.json")).at("regions").size(), 0u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::testing
