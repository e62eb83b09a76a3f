// DeclutterResult -> msg::DeclutteredGrid -> DeclutterResult keeps the grid and the summary.
#include <gtest/gtest.h>

#include <cmath>

#include "declutter_convert.hpp"

namespace semmap::declutter {
namespace {

TEST(DeclutterConvert, RoundTripKeepsGridAndSummary) {
  DeclutterResult r;
  r.decluttered.width = 3;
  r.decluttered.height = 2;
  r.decluttered.resolution_m = 0.1;
  r.decluttered.origin_x_m = -2.5;
  r.decluttered.origin_y_m = 4.0;
  r.decluttered.origin_yaw_rad = 0.25;
  r.decluttered.cells = {OccupancyGrid::kUnknown, 0, 100, 37, 0, OccupancyGrid::kUnknown};
  r.threshold = 0.42;
  r.threshold_automatic = true;
  r.directions_rad = {0.1, 1.6708};
  r.occupied_cells = 17;
  r.removed_cells = 5;
  msg::DeclutteredGrid m;
  to_msg(r, "robot7", 123456789, 9, m);
  EXPECT_EQ(m.robot_id(), "robot7");
  EXPECT_EQ(m.header().stamp_ns(), 123456789);
  EXPECT_EQ(m.header().frame_id(), "map");
  EXPECT_EQ(m.input_version(), 9u);
  EXPECT_EQ(m.cells()[0], 255);
  const DeclutterResult back = from_msg(m);
  EXPECT_EQ(back.decluttered.cells, r.decluttered.cells);
  EXPECT_EQ(back.decluttered.width, 3);
  EXPECT_EQ(back.decluttered.height, 2);
  EXPECT_DOUBLE_EQ(back.decluttered.resolution_m, 0.1);
  EXPECT_NEAR(back.decluttered.origin_x_m, -2.5, 1e-12);
  EXPECT_NEAR(back.decluttered.origin_y_m, 4.0, 1e-12);
  EXPECT_NEAR(back.decluttered.origin_yaw_rad, 0.25, 1e-12);
  EXPECT_EQ(back.threshold, 0.42);
  EXPECT_TRUE(back.threshold_automatic);
  EXPECT_EQ(back.directions_rad, r.directions_rad);
  EXPECT_EQ(back.occupied_cells, 17u);
  EXPECT_EQ(back.removed_cells, 5u);

  m.cells()[1] = 150;  // neither 0..100 nor 255
  EXPECT_THROW(from_msg(m), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::declutter
