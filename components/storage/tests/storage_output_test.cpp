#include "semmap/storage/storage_output.hpp"

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "semmap/core/map_server.hpp"
#include "semmap/storage/storage_render.hpp"

namespace semmap::storage {
namespace {

TEST(StorageOutput, FilesHoldTheRegionsAndTheMaskReadsBackAsTheStorageCells) {
  OccupancyGrid g;
  g.resolution_m = 0.1;
  g.width = 100;
  g.height = 60;
  g.origin_x_m = -3.0;
  g.origin_y_m = 2.0;
  g.cells.assign(static_cast<std::size_t>(g.width * g.height), OccupancyGrid::kFree);
  for (int x = 0; x < g.width; ++x) g.at(x, 30) = OccupancyGrid::kOccupied;  // a wall splits it in two
  FlowInput flow;
  flow.locations.push_back({{-2.5, 2.5}, 0.5});  // in a corner: it splits no region
  StorageOptions options;
  options.open_floor_width_m = 0;  // the halves are 3 m: aisles by the default rule
  const StorageResult r = find_storage(g, flow, {}, options);
  ASSERT_EQ(r.regions.size(), 2u);

  const std::string dir = ::testing::TempDir() + "/storage_output";
  std::filesystem::remove_all(dir);
  write_storage(dir, r, options);
  write_storage_png(dir + "/storage.png", g, r);

  std::ifstream in(dir + "/storage.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["frame"], "map");
  EXPECT_TRUE(j["used_flow"].get<bool>());
  ASSERT_EQ(j["regions"].size(), 2u);
  EXPECT_NEAR(j["regions"][0]["area_m2"].get<double>(), r.regions[0].area_m2, 1e-12);
  EXPECT_EQ(j["busy_locations"].size(), 1u);
  EXPECT_DOUBLE_EQ(j["options"]["clearance_m"].get<double>(), options.clearance_m);

  const OccupancyGrid mask = read_map_server_yaml(dir + "/storage_mask.yaml");
  ASSERT_EQ(mask.width, g.width);
  ASSERT_EQ(mask.height, g.height);
  EXPECT_DOUBLE_EQ(mask.origin_x_m, g.origin_x_m);
  EXPECT_DOUBLE_EQ(mask.origin_y_m, g.origin_y_m);
  for (std::size_t i = 0; i < mask.cells.size(); ++i) {
    ASSERT_EQ(mask.cells[i] == OccupancyGrid::kOccupied, r.storage[i] != 0) << i;
  }

  std::ifstream geo(dir + "/storage.geojson");
  const nlohmann::json gj = nlohmann::json::parse(geo);
  int polygons = 0, points = 0;
  for (const auto& f : gj["features"]) {
    polygons += f["geometry"]["type"] == "Polygon";
    points += f["geometry"]["type"] == "Point";
  }
  EXPECT_EQ(polygons, 2);
  EXPECT_EQ(points, 1);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/storage.png") > 0);
}

}  // namespace
}  // namespace semmap::storage
