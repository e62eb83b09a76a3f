#include <gtest/gtest.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/mapping/scan_sources.hpp"

namespace semmap::mapping {
namespace {

namespace fs = std::filesystem;

std::string fresh_dir(const std::string& tag) {
  const std::string dir = (fs::temp_directory_path() / ("semmap_sources_" + tag + "_" + std::to_string(::getpid()))).string();
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

PointCloud two_points() {
  PointCloud c;
  c.points = {{1.f, 2.f, 3.f}, {4.f, 5.f, 6.f}};
  return c;
}

TEST(ScanSources, KittiDirectoryReadsStampsFromTimesTxtAndRejectsAShortOne) {
  const std::string dir = fresh_dir("kitti");
  fs::create_directories(dir + "/velodyne");
  write_kitti_bin(dir + "/velodyne/000000.bin", two_points());
  write_kitti_bin(dir + "/velodyne/000001.bin", two_points());
  std::ofstream(dir + "/times.txt") << "0.000000e+00\n1.035500e-01\n";
  auto source = open_kitti(dir);
  ASSERT_EQ(source->size(), 2u);
  EXPECT_FALSE(source->planar());
  const ScanInput second = source->read(1);
  EXPECT_EQ(second.scan.stamp_ns, 103'550'000);
  EXPECT_EQ(second.scan.size(), 2u);
  EXPECT_FALSE(second.wheel_T_odom_sensor.has_value());
  std::ofstream(dir + "/times.txt") << "0.0\nfast\n";
  try {
    open_kitti(dir);
    FAIL() << "expected a ParseError";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), dir + "/times.txt:2: not a time in seconds (one finite number per line): 'fast'");
  }
  fs::remove_all(dir);
}

// Issue 18: "0.1 garbage" and "1e300" were read as stamps (the second as -9223372036.85 s).
TEST(ScanSources, KittiTimesTxtIsStrictAndNamesTheLine) {
  const std::string dir = fresh_dir("kitti_times");
  fs::create_directories(dir + "/velodyne");
  write_kitti_bin(dir + "/velodyne/000000.bin", two_points());
  write_kitti_bin(dir + "/velodyne/000001.bin", two_points());
  const auto error_of = [&](const std::string& times) {
    if (!times.empty()) std::ofstream(dir + "/times.txt") << times;  // (a fifo would block a writer)
    try {
      open_kitti(dir);
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string path = dir + "/times.txt";
  EXPECT_EQ(error_of("0.0\n\n0.1 garbage\n"), path + ":3: not a time in seconds (one finite number per line): '0.1 garbage'");
  EXPECT_EQ(error_of("0.0\n1e300\n"), path + ":2: time 1e300 s is beyond +-9.2e9 s (int64 nanoseconds)");
  EXPECT_EQ(error_of("0.0\n  0.5 \n"), "no error");  // blanks around the number are fine
  fs::remove(path);
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  EXPECT_EQ(error_of(""), path + ": not a regular file (a fifo, device or folder is refused)");
  fs::remove_all(dir);
}

TEST(ScanSources, CarmenScanBecomesAPlanarCloudWithoutNoReturns) {
  LaserScan2D scan;
  scan.stamp_s = 12.5;
  scan.angle_min_rad = -M_PI / 2;
  scan.angle_increment_rad = M_PI / 2;
  scan.ranges_m = {1.0f, 2.0f, 81.9f};  // right, ahead, a no-return to the left
  const PointCloud cloud = carmen_scan_cloud(scan, 50.0);
  ASSERT_EQ(cloud.size(), 2u);
  EXPECT_NEAR(cloud.points[0].x(), 0.0, 1e-6);
  EXPECT_NEAR(cloud.points[0].y(), -1.0, 1e-6);
  EXPECT_NEAR(cloud.points[1].x(), 2.0, 1e-6);
  EXPECT_EQ(cloud.points[1].z(), 0.0f);
  EXPECT_EQ(cloud.stamp_ns, 12'500'000'000);
}

TEST(ScanSources, ScanDirectoryPairsScansWithOdometryLines) {
  const std::string dir = fresh_dir("pcd");
  write_pcd(dir + "/b.pcd", two_points());
  write_pcd(dir + "/a.pcd", two_points());
  std::ofstream(dir + "/odom.tum") << "1.5 0 0 0 0 0 0 1\n1.6 0.1 0 0 0 0 0 1\n";
  auto source = open_scan_directory(dir, dir + "/odom.tum", 10.0);
  ASSERT_EQ(source->size(), 2u);
  const ScanInput second = source->read(1);  // b.pcd: name order
  EXPECT_EQ(second.scan.stamp_ns, 1'600'000'000);
  ASSERT_TRUE(second.wheel_T_odom_sensor.has_value());
  EXPECT_NEAR(second.wheel_T_odom_sensor->translation().x(), 0.1, 1e-12);
  auto by_rate = open_scan_directory(dir, "", 4.0);
  EXPECT_EQ(by_rate->read(1).scan.stamp_ns, 250'000'000);
  fs::remove_all(dir);
}

TEST(ScanSources, StampProblemsAreNamedAndCleanStampsAreNot) {
  EXPECT_FALSE(stamp_problem({}).has_value());
  EXPECT_FALSE(stamp_problem({1, 2, 3}).has_value());
  EXPECT_EQ(stamp_problem({0, 0, 0}).value().rfind("all 3 scans carry the same stamp (0)", 0), 0u);
  EXPECT_EQ(stamp_problem({5, 5}).value().rfind("all 2 scans carry the same stamp;", 0), 0u);
  EXPECT_EQ(stamp_problem({1, 1, 2, 2}).value().rfind("4 scans carry 2 distinct stamps;", 0), 0u);
  EXPECT_EQ(stamp_problem({1, 3, 2, 4}).value().rfind("4 scans carry 4 distinct stamps, 1 going back in time;", 0), 0u);
}

// orebro's SICK reports 32.759-32.767 m for "no return", below the 50 m cut: 2.3 % of its readings
// sit within 0.2 % of the largest one. A log whose largest reading is a single real echo has none.
TEST(ScanSources, ASaturatedErrorCodeBelowTheRangeCutIsFoundAndARealFarEchoIsNot) {
  CarmenLog log;
  for (int s = 0; s < 10; ++s) {
    LaserScan2D scan;
    for (int i = 0; i < 100; ++i) scan.ranges_m.push_back(1.0f + 0.01f * static_cast<float>(i));
    log.front_scans.push_back(scan);
  }
  log.front_scans[3].ranges_m[7] = 30.0f;  // one real far echo
  EXPECT_FALSE(saturated_reading_m(log, 50.0).has_value());
  for (int i = 0; i < 6; ++i) {
    log.front_scans[4].ranges_m[static_cast<std::size_t>(i)] = 32.767f;
    log.front_scans[5].ranges_m[static_cast<std::size_t>(i)] = 32.763f;
  }
  log.front_scans[5].ranges_m[9] = 81.91f;  // beyond the cut: no return already
  const auto saturated = saturated_reading_m(log, 50.0);
  ASSERT_TRUE(saturated.has_value());
  EXPECT_NEAR(*saturated, 32.763, 1e-3);
}

}  // namespace
}  // namespace semmap::mapping
