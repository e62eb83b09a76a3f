#include "semmap/places/places_output.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include <filesystem>
#include <unistd.h>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

namespace semmap::places {
namespace {

std::string temp_dir() {
  const auto dir = std::filesystem::temp_directory_path() / ("places_output_test_" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  return dir.string();
}

PlaceCategories three_scans() {
  return categorise_places({Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)}, 0.1);
}

TEST(PlacesOutput, JsonHoldsEachScansCategoryAndPath) {
  const PlaceCategories c = three_scans();
  const auto j = nlohmann::json::parse(places_json(c, {"a.pcd", "b.pcd", "c.pcd"}, {}));
  EXPECT_EQ(j["category_count"], 2);
  ASSERT_EQ(j["scans"].size(), 3u);
  EXPECT_EQ(j["scans"][0]["file"], "a.pcd");
  EXPECT_EQ(j["scans"][0]["category"], j["scans"][1]["category"]);
  EXPECT_NE(j["scans"][0]["category"], j["scans"][2]["category"]);
  EXPECT_EQ(j["scans"][2]["path"].size(), 1u);
  EXPECT_EQ(j["nodes"].size(), 3u);
  EXPECT_EQ(j["category_sizes"], (nlohmann::json{2, 1}));
  EXPECT_THROW(places_json(c, {"a.pcd"}, {}), std::invalid_argument);
}

TEST(PlacesOutput, StreamJsonNamesScansBySeqAndStampAndHoldsEveryDescriptorOption) {
  const PlaceCategories c = three_scans();
  PlaceDescriptorOptions o;
  o.ndt.cap_elevation_deg = 70;
  const auto j = nlohmann::json::parse(places_json(c, std::vector<ScanStamp>{{7, 700}, {8, 800}, {9, 900}}, o));
  ASSERT_EQ(j["scans"].size(), 3u);
  EXPECT_EQ(j["scans"][1]["seq"], 8);
  EXPECT_EQ(j["scans"][1]["stamp_ns"], 800);
  EXPECT_FALSE(j["scans"][1].contains("file"));
  EXPECT_EQ(j["descriptor"]["cap_elevation_deg"], 70.0);
  for (const char* key : {"cell_m", "min_points_per_cell", "linear_ratio", "planar_ratio", "planar_azimuth_bins",
                          "planar_elevation_rings", "spherical_bins", "range_limits_m", "perpendicular_tie_ratio", "bins"}) {
    EXPECT_TRUE(j["descriptor"].contains(key)) << key;
  }
  EXPECT_EQ(j["descriptor"]["kind"], "ndt_histogram+openness");
  EXPECT_EQ(j["descriptor"]["bins"], o.ndt.size() + o.openness.size());
  for (const char* key : {"weight", "azimuth_sectors", "band_below_m", "band_above_m", "min_range_m", "range_edges_m"}) {
    EXPECT_TRUE(j["descriptor"]["openness"].contains(key)) << key;
  }
  o.kind = PlaceDescriptorKind::kNdtHistogram;  // the seed's: no openness block
  const auto seed = nlohmann::json::parse(places_json(c, std::vector<ScanStamp>{{7, 700}, {8, 800}, {9, 900}}, o));
  EXPECT_EQ(seed["descriptor"]["kind"], "ndt_histogram");
  EXPECT_EQ(seed["descriptor"]["bins"], 144);
  EXPECT_FALSE(seed["descriptor"].contains("openness"));
}

TEST(PlacesOutput, ImagesAreWrittenAndUnwritablePathsThrow) {
  const std::string dir = temp_dir();
  const PlaceCategories c = three_scans();
  write_dendrogram_png(dir + "/dendrogram.png", c);
  write_positions_png(dir + "/positions.png", c, {Eigen::Vector2d(0, 0), std::nullopt, Eigen::Vector2d(10, 5)});
  EXPECT_FALSE(cv::imread(dir + "/dendrogram.png").empty());
  const cv::Mat positions = cv::imread(dir + "/positions.png");
  ASSERT_FALSE(positions.empty());
  EXPECT_GT(positions.cols, positions.rows);  // 10 x 5 m of scans
  EXPECT_THROW(write_dendrogram_png(dir + "/missing/dendrogram.png", c), std::runtime_error);
  // Over a 20 x 10 m map at 0.1 m, the image covers the map, whatever the scans' extent.
  OccupancyGrid map;
  map.width = 200;
  map.height = 100;
  map.resolution_m = 0.1;
  map.cells.assign(200 * 100, OccupancyGrid::kFree);
  write_positions_png(dir + "/over_map.png", c, {Eigen::Vector2d(1, 1), std::nullopt, Eigen::Vector2d(2, 1)}, 420, &map);
  const cv::Mat over_map = cv::imread(dir + "/over_map.png");
  ASSERT_FALSE(over_map.empty());
  EXPECT_EQ(over_map.cols, 420);
  EXPECT_EQ(over_map.rows, 20 + 20 + 190);  // margins + 10 m at 19 px/m
  // A map with its origin away from zero and turned by 90 degrees: a scan at grid-frame (5, 2) m is
  // drawn 5 m right of and 2 m above the image's lower-left map corner (19 px/m, 20 px margins).
  map.origin_x_m = 100;
  map.origin_y_m = 50;
  map.origin_yaw_rad = M_PI / 2;
  const Eigen::Vector2d at_5_2(100 - 2, 50 + 5);  // origin + R(90 deg) (5, 2)
  write_positions_png(dir + "/turned_map.png", c, {at_5_2, std::nullopt, std::nullopt}, 420, &map);
  const cv::Mat turned = cv::imread(dir + "/turned_map.png");
  ASSERT_EQ(turned.rows, 230);
  const cv::Vec3b dot = turned.at<cv::Vec3b>(230 - 20 - 2 * 19, 20 + 5 * 19);
  const Eigen::Vector3i expected = category_colour_bgr(c.category_of_scan[0]);
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(dot[k], expected(k), 2) << k;  // PNG is lossless; 2 for the rounding
  write_dendrogram_png(dir + "/empty.png", categorise_places({}, 0.1));  // "no scans", not a crash
  EXPECT_FALSE(cv::imread(dir + "/empty.png").empty());
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::places
