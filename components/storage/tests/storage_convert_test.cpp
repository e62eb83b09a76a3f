// The storage regions message both ways (storage_node's writer, the report's and recorder's
// readers): a result survives the round trip, and a foreign writer's inconsistent sample is refused
// by name rather than read into a wrong map.
#include <gtest/gtest.h>

#include <cmath>

#include "storage_convert.hpp"

namespace semmap::storage {
namespace {

StorageResult example() {
  StorageResult r;
  r.grid.resolution_m = 0.05;
  r.grid.width = 4;
  r.grid.height = 3;
  r.grid.origin_x_m = -1.5;
  r.grid.origin_y_m = 2.25;
  r.grid.origin_yaw_rad = 0.3;
  r.storage = {0, 1, 1, 0, 0, 1, 1, 0, 0, 0, 0, 0};
  r.busy.assign(12, 0);
  StorageRegion region;
  region.id = 7;
  region.area_m2 = 0.01;
  region.centroid_m = {-1.4, 2.3};
  region.polygon_m = {{-1.45, 2.25}, {-1.35, 2.25}, {-1.35, 2.35}};
  r.regions = {region};
  r.busy_locations_m = {{0.5, 0.25}};
  r.used_flow = true;
  r.busy_intensity_threshold = 0.125;
  r.traversable_area_m2 = 0.03;
  r.busy_area_m2 = 0.0025;
  r.storage_area_m2 = 0.01;
  return r;
}

TEST(StorageConvert, ARoundTripKeepsEveryField) {
  msg::StorageRegions m;
  m.robot_id("fleet");
  to_msg(example(), m);
  const StorageResult back = from_msg(m);
  const StorageResult want = example();
  EXPECT_EQ(back.grid.width, want.grid.width);
  EXPECT_EQ(back.grid.height, want.grid.height);
  EXPECT_EQ(back.grid.resolution_m, want.grid.resolution_m);
  EXPECT_NEAR(back.grid.origin_x_m, want.grid.origin_x_m, 1e-12);
  EXPECT_NEAR(back.grid.origin_y_m, want.grid.origin_y_m, 1e-12);
  EXPECT_NEAR(back.grid.origin_yaw_rad, want.grid.origin_yaw_rad, 1e-12);  // through a quaternion
  EXPECT_EQ(back.storage, want.storage);
  EXPECT_EQ(back.busy, std::vector<std::uint8_t>(12, 0)) << "not carried: cleared to the grid's size";
  ASSERT_EQ(back.regions.size(), 1u);
  EXPECT_EQ(back.regions[0].id, 7);
  EXPECT_EQ(back.regions[0].area_m2, 0.01);
  EXPECT_EQ(back.regions[0].centroid_m, want.regions[0].centroid_m);
  EXPECT_EQ(back.regions[0].polygon_m, want.regions[0].polygon_m);
  EXPECT_EQ(back.busy_locations_m, want.busy_locations_m);
  EXPECT_TRUE(back.used_flow);
  EXPECT_EQ(back.busy_intensity_threshold, 0.125);
  EXPECT_EQ(back.traversable_area_m2, 0.03);
  EXPECT_EQ(back.busy_area_m2, 0.0025);
  EXPECT_EQ(back.storage_area_m2, 0.01);
}

TEST(StorageConvert, AForeignSampleWithABadMaskResolutionOrOriginIsRefusedByName) {
  msg::StorageRegions m;
  m.robot_id("fleet");
  to_msg(example(), m);
  msg::StorageRegions short_mask = m;
  short_mask.mask().pop_back();
  EXPECT_THROW(from_msg(short_mask), std::invalid_argument);
  for (double resolution : {0.0, -0.05, double(NAN), double(INFINITY)}) {
    msg::StorageRegions bad = m;
    bad.resolution_m(resolution);
    try {
      from_msg(bad);
      ADD_FAILURE() << "resolution " << resolution << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("storage regions of fleet: resolution"), std::string::npos) << e.what();
    }
  }
  msg::StorageRegions bad_origin = m;
  bad_origin.origin().position().x(NAN);
  try {
    from_msg(bad_origin);
    ADD_FAILURE() << "a NaN origin accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("origin is not finite"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semmap::storage
