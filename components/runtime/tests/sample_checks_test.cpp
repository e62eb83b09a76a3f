// Every defect the red-team sent over DDS is refused by the checks, with a fixed cause; samples
// semmap's own writers produce pass.
#include "semmap/runtime/sample_checks.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "semmap/runtime/convert.hpp"

namespace semmap::runtime {
namespace {

msg::OccupancyGrid good_grid() {
  OccupancyGrid grid;
  grid.resolution_m = 0.05;
  grid.width = 4;
  grid.height = 3;
  grid.cells.assign(12, 0);
  grid.cells[5] = 100;
  grid.cells[6] = -1;
  msg::OccupancyGrid m;
  to_msg(grid, "robot1", 7, m);
  return m;
}

std::string cause(const SampleCheck& check) { return check ? check->cause : std::string("(passed)"); }

TEST(SampleChecks, SamplesOfSemmapsOwnWritersPass) {
  EXPECT_FALSE(check_sample(good_grid(), default_resource_limits()));
  PointCloud cloud;
  cloud.points = {{1, 2, 3}, {4, 5, 6}};
  msg::PointCloud m;
  to_msg(cloud, "fleet", m);
  EXPECT_FALSE(check_sample(m, default_resource_limits()));
  Trajectory t{{1, Eigen::Isometry3d::Identity()}};
  EXPECT_FALSE(check_sample(to_msg(t, "robot_2-b", "map", 1), default_resource_limits()));
}

TEST(SampleChecks, ARobotIdThatIsAPathOrForgesALogLineIsRefused) {
  for (const std::string& id : std::vector<std::string>{"../../../../x", "..", "", "a/b", "r1\n2026-12-21T00:00:00Z INFO forged", std::string(65, 'r')}) {
    msg::OccupancyGrid m = good_grid();
    m.robot_id(id);
    EXPECT_EQ(cause(check_sample(m, default_resource_limits())), "robot_id is not 1 to 64 of A-Z a-z 0-9 _ -") << id;
  }
}

TEST(SampleChecks, AGridOverTheCellLimitOrInconsistentIsRefusedBeforeAnyAllocation) {
  ResourceLimits limits;
  limits.max_grid_cells = 1000;
  msg::OccupancyGrid wide = good_grid();
  wide.width(40000);
  wide.height(1);
  wide.resolution_m(100.0);
  EXPECT_EQ(cause(check_sample(wide, limits)), "more grid cells than the limit");
  EXPECT_EQ(check_sample(wide, limits)->detail, "40000, limit 1000");

  msg::OccupancyGrid overflow = good_grid();  // 2^32-1 squared must not wrap around to a small count
  overflow.width(0xffffffffu);
  overflow.height(0xffffffffu);
  EXPECT_EQ(cause(check_sample(overflow, default_resource_limits())), "more grid cells than the limit");

  msg::OccupancyGrid mismatch = good_grid();
  mismatch.cells().pop_back();
  EXPECT_EQ(cause(check_sample(mismatch, limits)), "grid cell count is not width x height");

  for (double resolution : {0.0, -0.05, 1e-9, 1e9, std::nan("")}) {
    msg::OccupancyGrid bad = good_grid();
    bad.resolution_m(resolution);
    EXPECT_EQ(cause(check_sample(bad, limits)), "grid resolution outside [0.001, 100] m") << resolution;
  }
  msg::OccupancyGrid value = good_grid();
  value.cells()[0] = 101;
  EXPECT_EQ(cause(check_sample(value, limits)), "a cell is neither 0..100 nor 255 (unknown)");
}

TEST(SampleChecks, AZeroOrGarbageQuaternionAndNonFiniteNumbersAreRefused) {
  msg::OccupancyGrid zero = good_grid();
  zero.origin().orientation().w(0.0);
  EXPECT_EQ(cause(check_sample(zero, default_resource_limits())), "origin orientation is not a unit quaternion");
  msg::OccupancyGrid nan = good_grid();
  nan.origin().position().x(std::numeric_limits<double>::quiet_NaN());
  EXPECT_EQ(cause(check_sample(nan, default_resource_limits())), "origin is not finite");
  msg::OccupancyGrid far = good_grid();
  far.origin().position().y(1e300);
  EXPECT_EQ(cause(check_sample(far, default_resource_limits())), "origin is farther than 1e7 m from the origin");

  msg::Keyframe keyframe;
  keyframe.robot_id("robot1");
  keyframe.pose().orientation().w(1.0);
  EXPECT_FALSE(check_sample(keyframe, default_resource_limits()));
  keyframe.covariance().values()[7] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(cause(check_sample(keyframe, default_resource_limits())), "covariance is not finite");
}

TEST(SampleChecks, CountsAreCheckedAgainstTheLimitsAndEachOther) {
  ResourceLimits limits;
  limits.max_cloud_points = 2;
  msg::PointCloud cloud;
  cloud.robot_id("robot1");
  cloud.xyz({1, 2, 3, 4, 5, 6, 7, 8, 9});
  EXPECT_EQ(cause(check_sample(cloud, limits)), "more points than the limit");
  cloud.xyz({1, 2, 3, 4});
  EXPECT_EQ(cause(check_sample(cloud, limits)), "xyz is not a whole number of points");
  cloud.xyz({1, 2, 3});
  cloud.intensity({1, 2});
  EXPECT_EQ(cause(check_sample(cloud, limits)), "intensity count is neither 0 nor the point count");

  msg::PeopleDetections people;
  people.robot_id("robot1");
  people.detections().resize(1);
  people.detections()[0].confidence(2.0);
  EXPECT_EQ(cause(check_sample(people, limits)), "a detection's confidence is outside [0, 1]");

  msg::PlaceCategories places;
  places.robot_id("robot1");
  places.category_count(2);
  places.scans().resize(1);
  places.scans()[0].category(5);
  EXPECT_EQ(cause(check_sample(places, limits)), "a scan's category is outside [0, category_count)");

  msg::Status status;
  status.robot_id("robot1");
  status.component_name("declutter\nforged line");
  EXPECT_EQ(cause(check_sample(status, limits)), "component_name holds a control character");
}

}  // namespace
}  // namespace semmap::runtime
