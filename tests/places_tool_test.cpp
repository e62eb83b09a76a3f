// semmap places as a user runs it: aisle and hall scans (turned to different headings) in, two
// categories, places.json, dendrogram.png and positions.png out; and what it says about bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include <Eigen/Geometry>

#include "process_harness.hpp"
#include "semmap/core/pcd.hpp"

namespace semmap::testing {
namespace {

using nlohmann::json;

void add_plane(PointCloud& cloud, const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
               double step_m) {
  const int nu = static_cast<int>(u.norm() / step_m), nv = static_cast<int>(v.norm() / step_m);
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) cloud.points.push_back((origin + u * (double(i) / nu) + v * (double(j) / nv)).cast<float>());
  }
}

// An aisle (racks 1.5 m either side) or an open hall (floor and one far wall), turned by yaw.
PointCloud scene(bool aisle, double yaw_rad) {
  PointCloud c;
  if (aisle) {
    add_plane(c, {-15, -1.5, -1.2}, {30, 0, 0}, {0, 3, 0}, 0.1);
    add_plane(c, {-15, -1.5, -1.2}, {30, 0, 0}, {0, 0, 4}, 0.1);
    add_plane(c, {-15, 1.5, -1.2}, {30, 0, 0}, {0, 0, 4}, 0.1);
  } else {
    add_plane(c, {-15, -15, -1.2}, {30, 0, 0}, {0, 30, 0}, 0.2);
    add_plane(c, {14, -15, -1.2}, {0, 30, 0}, {0, 0, 6}, 0.2);
  }
  const Eigen::Matrix3f r = Eigen::AngleAxisf(static_cast<float>(yaw_rad), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  for (Eigen::Vector3f& p : c.points) p = r * p;
  return c;
}

TEST(PlacesTool, AislesAndHallsBecomeTwoCategoriesWhateverTheHeading) {
  const std::string dir = make_temp_dir("places_tool");
  std::filesystem::create_directories(dir + "/scans");
  std::string tum = "# t x y z qx qy qz qw\n";
  for (int i = 0; i < 6; ++i) {
    char name[32];
    std::snprintf(name, sizeof name, "/scans/%06d.pcd", i);
    write_pcd(dir + name, scene(i < 3, 0.7 * i));
    tum += std::to_string(i) + " " + std::to_string(i < 3 ? i : 20 + i) + " 0 0 0 0 0 1\n";
  }
  write_file(dir + "/poses.tum", tum);
  const ToolRun run =
      run_semmap({"places", "--scans", dir + "/scans", "--delta", "0.2", "--out", dir + "/out", "--poses", dir + "/poses.tum"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("2 categories"), std::string::npos) << run.out;
  const json places = json::parse(read_file(dir + "/out/places.json"));
  ASSERT_EQ(places["scans"].size(), 6u);
  EXPECT_EQ(places["scans"][0]["file"], "000000.pcd");
  for (int i = 1; i < 3; ++i) EXPECT_EQ(places["scans"][i]["category"], places["scans"][0]["category"]) << i;
  for (int i = 4; i < 6; ++i) EXPECT_EQ(places["scans"][i]["category"], places["scans"][3]["category"]) << i;
  EXPECT_NE(places["scans"][0]["category"], places["scans"][3]["category"]);
  EXPECT_EQ(places["scans"][0]["path"].size(), 1u);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/out/dendrogram.png") > 0);
  EXPECT_TRUE(std::filesystem::file_size(dir + "/out/positions.png") > 0);
}

TEST(PlacesTool, BadInputGetsClearMessages) {
  const std::string dir = make_temp_dir("places_tool_bad");
  write_pcd(dir + "/a.pcd", scene(true, 0));
  write_pcd(dir + "/empty.pcd", PointCloud{});

  ToolRun run = run_semmap({"places", dir + "/a.pcd", "--delta", "0", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--delta: must be > 0"), std::string::npos) << run.err;

  std::filesystem::create_directories(dir + "/none");
  run = run_semmap({"places", "--scans", dir + "/none", "--delta", "0.1", "--out", dir + "/out"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("no scans"), std::string::npos) << run.err;

  // One scan and an empty one: each its own category, the empty one noted.
  run = run_semmap({"places", dir + "/a.pcd", dir + "/empty.pcd", "--delta", "0.1", "--out", dir + "/out"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.err.find("empty.pcd: 0 points give no NDT cell"), std::string::npos) << run.err;
  EXPECT_NE(run.out.find("2 categories"), std::string::npos) << run.out;

  // The same scan twice: one category at any delta.
  run = run_semmap({"places", dir + "/a.pcd", dir + "/a.pcd", "--delta", "1e-9", "--out", dir + "/out"}, dir);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("1 categories"), std::string::npos) << run.out;

  run = run_semmap({"places", dir + "/a.pcd", "--delta", "0.1", "--out", dir + "/out", "--map", dir + "/map.yaml"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("--map: draws under positions.png, which needs --poses"), std::string::npos) << run.err;

  write_file(dir + "/labels.csv", "stamp_ns,aisle\n1,in\n");
  run = run_semmap({"places", dir + "/a.pcd", "--delta", "0.1", "--out", dir + "/out", "--labels", dir + "/labels.csv"}, dir);
  EXPECT_EQ(run.exit_code, 2);
  EXPECT_NE(run.err.find("labels.csv:1: the header has no \"seq\" column"), std::string::npos) << run.err;
}

}  // namespace
}  // namespace semmap::testing
