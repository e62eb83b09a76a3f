#include <gtest/gtest.h>

#include "semmap/occupancy/keyframe_pairing.hpp"

namespace semmap::occupancy {
namespace {

PointCloud one_point() {
  PointCloud c;
  c.points = {{1.f, 0.f, 0.f}};
  return c;
}

Eigen::Isometry3d at_x(double x_m) { return Eigen::Isometry3d(Eigen::Translation3d(x_m, 0.0, 0.0)); }

// Distinct stamps: a cloud waits until the trajectory has its stamp.
TEST(WaitingKeyframes, ACloudWaitsForThePoseOfItsStamp) {
  OccupancyMapper mapper(OccupancyOptions{});
  WaitingKeyframes waiting;
  waiting.add(10, one_point());
  waiting.add(20, one_point());
  EXPECT_EQ(waiting.place({{10, at_x(1.0)}}, mapper), 1u);
  EXPECT_EQ(waiting.size(), 1u);
  EXPECT_EQ(waiting.place({{10, at_x(1.0)}, {20, at_x(2.0)}}, mapper), 1u);
  EXPECT_TRUE(waiting.empty());
  const Trajectory held = mapper.keyframe_poses();
  ASSERT_EQ(held.size(), 2u);
  EXPECT_EQ(held[1].T_frame_body.translation().x(), 2.0);
}

// orebro over DDS: every stamp 0. The k-th cloud of a stamp takes its k-th pose, also when the
// clouds and the poses arrive a few at a time (the pose graph republishes every keyframe's pose).
TEST(WaitingKeyframes, CloudsThatShareAStampTakeThatStampsPosesInOrder) {
  OccupancyMapper mapper(OccupancyOptions{});
  WaitingKeyframes waiting;
  waiting.add(0, one_point());
  waiting.add(0, one_point());
  EXPECT_EQ(waiting.place({{0, at_x(0.0)}}, mapper), 1u);  // the second waits for a second pose
  waiting.add(0, one_point());
  EXPECT_EQ(waiting.place({{0, at_x(0.0)}, {0, at_x(1.0)}, {0, at_x(2.0)}}, mapper), 2u);
  EXPECT_TRUE(waiting.empty());
  const Trajectory held = mapper.keyframe_poses();
  ASSERT_EQ(held.size(), 3u);
  for (std::size_t k = 0; k < 3; ++k) EXPECT_EQ(held[k].T_frame_body.translation().x(), static_cast<double>(k));
}

}  // namespace
}  // namespace semmap::occupancy
