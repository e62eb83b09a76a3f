#include <filesystem>

#include <gtest/gtest.h>

#include "corpus.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/tum.hpp"

namespace semmap {
namespace {

TEST(Tum, RoundTripKeepsStampsExactly) {
  Trajectory trajectory;
  for (int i = 0; i < 5; ++i) {
    PoseStamped pose;
    pose.stamp_ns = 1'700'000'000'123'456'789LL + i * 100'000'001LL;
    pose.T_frame_body = Eigen::Translation3d(i, -i, 0.5 * i) * Eigen::AngleAxisd(0.3 * i, Eigen::Vector3d::UnitZ());
    trajectory.push_back(pose);
  }
  const std::string path = (std::filesystem::temp_directory_path() / "semmap_tum_test.txt").string();
  write_tum(path, trajectory);
  const Trajectory back = read_tum(path);
  ASSERT_EQ(back.size(), trajectory.size());
  for (std::size_t i = 0; i < back.size(); ++i) {
    EXPECT_EQ(back[i].stamp_ns, trajectory[i].stamp_ns);
    EXPECT_TRUE(back[i].T_frame_body.isApprox(trajectory[i].T_frame_body, 1e-8));
  }
  std::filesystem::remove(path);
}

TEST(Tum, RejectsBadLinesWithLineNumbers) {
  auto error = [](const std::string& text) {
    try {
      parse_tum(text, "p.txt");
    } catch (const ParseError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_EQ(error("# c\n1 0 0 0 0 0 0 1\n2 0 0 0 0 0 1\n"),
            "p.txt:3: expected 8 values (timestamp tx ty tz qx qy qz qw), got 7");
  EXPECT_EQ(error("1 0 0 x 0 0 0 1\n"), "p.txt:1: value 4 is not a finite number: 'x'");
  EXPECT_EQ(error("1 0 0 0 0 0 0 2\n"), "p.txt:1: quaternion is not of unit length (|q| = 2.000000)");
}

TEST(Tum, CorpusOfMutatedFilesIsRejectedCleanly) {
  const std::string text =
      "# timestamp tx ty tz qx qy qz qw\n1700000000.000000001 1 2 3 0 0 0 1\n1700000000.1 1.5 2 3 0 0 0.7071068 0.7071068\n"
      "1.7e9 0 0 0 1 0 0 0\n";
  EXPECT_GT(testing::expect_parse_or_reject(text, [](const std::string& t) { parse_tum(t, "corpus.tum"); }), 0u);
}

TEST(Kitti, RoundTripAndSizeCheck) {
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  cloud.intensity = {0.5f, 0.25f};
  const std::string path = (std::filesystem::temp_directory_path() / "semmap_kitti_test.bin").string();
  write_kitti_bin(path, cloud);
  const PointCloud back = read_kitti_bin(path);
  EXPECT_EQ(back.points, cloud.points);
  EXPECT_EQ(back.intensity, cloud.intensity);
  std::filesystem::resize_file(path, 30);
  EXPECT_THROW(read_kitti_bin(path), ParseError);
  std::filesystem::remove(path);
}

}  // namespace
}  // namespace semmap
