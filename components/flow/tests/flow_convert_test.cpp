// CliffMap -> msg::FlowMap -> CliffMap gives the same map.
#include "flow_convert.hpp"

#include <gtest/gtest.h>

namespace semmap::flow {
namespace {

TEST(FlowConvert, RoundTripIsExact) {
  CliffMap map;
  map.grid_m = 0.5;
  map.radius_m = 0.75;
  CliffLocation l;
  l.position_m = {1.5, -2.0};
  l.p = 0.25;
  l.q = 0.8;
  CliffComponent c;
  c.weight = 0.6;
  c.heading_rad = 6.1;
  c.speed_mps = 1.3;
  c.covariance << 0.02, -0.004, -0.004, 0.05;
  l.components = {c, c};
  l.components[1].weight = 0.4;
  l.components[1].heading_rad = 3.0;
  map.locations = {l, CliffLocation{}};

  msg::FlowMap m;
  to_msg(map, "robot7", 123456789, 3, 4200, m);
  EXPECT_EQ(m.robot_id(), "robot7");
  EXPECT_EQ(m.header().stamp_ns(), 123456789);
  EXPECT_EQ(m.header().frame_id(), "map");
  EXPECT_EQ(m.version(), 3u);
  EXPECT_EQ(m.observations(), 4200u);
  const CliffMap back = from_msg(m);
  EXPECT_EQ(back.grid_m, 0.5);
  EXPECT_EQ(back.radius_m, 0.75);
  ASSERT_EQ(back.locations.size(), 2u);
  EXPECT_EQ(back.locations[0].position_m, l.position_m);
  EXPECT_EQ(back.locations[0].p, 0.25);
  EXPECT_EQ(back.locations[0].q, 0.8);
  ASSERT_EQ(back.locations[0].components.size(), 2u);
  for (std::size_t j = 0; j < 2; ++j) {
    EXPECT_EQ(back.locations[0].components[j].weight, l.components[j].weight);
    EXPECT_EQ(back.locations[0].components[j].heading_rad, l.components[j].heading_rad);
    EXPECT_EQ(back.locations[0].components[j].speed_mps, l.components[j].speed_mps);
    EXPECT_EQ(back.locations[0].components[j].covariance, l.components[j].covariance);
  }
  EXPECT_TRUE(back.locations[1].components.empty());
}

}  // namespace
}  // namespace semmap::flow
