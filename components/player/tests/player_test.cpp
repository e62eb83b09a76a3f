#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/player/scan_source.hpp"

namespace semmap::player {
namespace {

namespace fs = std::filesystem;

class ScanDirectory : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("semmap_player_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
                                         ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::create_directories(dir_);
    for (int i = 0; i < 3; ++i) {
      PointCloud cloud;
      cloud.points = {{float(i), 0, 0}, {0, float(i), 0}};
      write_pcd((dir_ / ("scan_" + std::to_string(i) + ".pcd")).string(), cloud);
    }
  }
  void TearDown() override { fs::remove_all(dir_); }
  config::Node params(const std::string& yaml) { return config::Node::from_string(yaml, "params.yaml"); }
  fs::path dir_;
};

TEST(PlayerOptions, DefaultsAreValid) { EXPECT_FALSE(PlayerOptions{}.Validate().has_value()); }

TEST_F(ScanDirectory, PlaysFilesInNameOrder) {
  PlayerOptions options = read_player_options(params("source: pcd_directory\npath: " + dir_.string() + "\n"));
  auto source = open_scan_source(options);
  ASSERT_EQ(source->size(), 3u);
  EXPECT_EQ(source->load(2).points[0], Eigen::Vector3f(2, 0, 0));
  EXPECT_FALSE(source->ground_truth().has_value());
}

TEST_F(ScanDirectory, PlaysKittiBinFiles) {
  PointCloud cloud;
  cloud.points = {{1, 2, 3}};
  cloud.intensity = {0.5f};
  write_kitti_bin((dir_ / "000001.bin").string(), cloud);
  write_kitti_bin((dir_ / "000000.bin").string(), PointCloud{});
  auto source = open_scan_source(read_player_options(params("source: kitti_directory\npath: " + dir_.string() + "\n")));
  ASSERT_EQ(source->size(), 2u);  // the .pcd files beside them are not KITTI scans
  EXPECT_TRUE(source->load(0).empty());
  EXPECT_EQ(source->load(1).points, cloud.points);
  EXPECT_EQ(source->load(1).intensity, cloud.intensity);
}

TEST_F(ScanDirectory, MalformedScanIsReportedWithItsFile) {
  std::ofstream((dir_ / "scan_1.pcd").string()) << "FIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nWIDTH 9\nPOINTS 9\nDATA binary\n";
  auto source = open_scan_source(read_player_options(params("source: pcd_directory\npath: " + dir_.string() + "\n")));
  try {
    source->load(1);
    FAIL() << "expected a ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(e.file(), (dir_ / "scan_1.pcd").string());
  }
  EXPECT_NO_THROW(source->load(2));
}

TEST_F(ScanDirectory, GroundTruthMustHaveOnePosePerScan) {
  Trajectory truth(2);
  write_tum((dir_ / "truth.tum").string(), truth);
  PlayerOptions options = read_player_options(params("source: pcd_directory\npath: " + dir_.string() +
                                                     "\nground_truth_tum: " + (dir_ / "truth.tum").string() + "\n"));
  EXPECT_THROW(open_scan_source(options), ParseError);
}

TEST_F(ScanDirectory, BadParamsNameTheirKey) {
  auto error = [&](const std::string& yaml) {
    try {
      read_player_options(params(yaml));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("rate_hz: 0\n"), "params.yaml:1: rate_hz: must be in [0.001, 10000] (got 0)");
  EXPECT_EQ(error("source: lidar\n"), "params.yaml:1: source: must be pcd_directory, kitti_directory or synthetic (got lidar)");
  EXPECT_EQ(error("source: pcd_directory\npath: /nonexistent\n"), "params.yaml:2: path: not a directory: /nonexistent");
  EXPECT_EQ(error("synthetic:\n  rings: 0\n"), "params.yaml:1: synthetic.rings: must be in [1, 128] (got 0)");
}

}  // namespace
}  // namespace semmap::player
