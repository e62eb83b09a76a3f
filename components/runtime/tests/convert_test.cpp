#include "semmap/runtime/convert.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semmap::runtime {
namespace {

TEST(Convert, PoseRoundTrip) {
  const Eigen::Isometry3d T = Eigen::Translation3d(1.5, -2.25, 0.125) *
                              Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized());
  EXPECT_TRUE(from_msg(to_msg(T)).isApprox(T, 1e-12));
}

TEST(Convert, ZeroQuaternionIsRejected) {
  msg::Pose3 pose;  // all zeros
  EXPECT_THROW(from_msg(pose), std::invalid_argument);
}

TEST(Convert, CovarianceRoundTripIsRowMajorAndExact) {
  Covariance6 c;
  for (int i = 0; i < 36; ++i) c(i / 6, i % 6) = i * 0.5;
  const msg::Covariance6 m = to_msg(c);
  EXPECT_EQ(m.values()[1], 0.5);   // row 0, column 1
  EXPECT_EQ(m.values()[6], 3.0);   // row 1, column 0
  EXPECT_EQ(from_msg(m), c);
}

TEST(Convert, PointCloudRoundTripIsExact) {
  PointCloud cloud;
  cloud.frame_id = "sensor";
  cloud.stamp_ns = 123456789012345;
  cloud.seq = 42;
  cloud.sensor_origin = {0.5, 0.25, 1.75};
  for (int i = 0; i < 100; ++i) {
    cloud.points.emplace_back(i * 0.1f, -i * 0.3f, i * 1e-3f);
    cloud.intensity.push_back(static_cast<float>(i));
  }
  msg::PointCloud m;
  to_msg(cloud, "robot7", m);
  EXPECT_EQ(m.robot_id(), "robot7");
  EXPECT_EQ(m.xyz().size(), 300u);
  EXPECT_EQ(m.xyz()[3], cloud.points[1].x());
  const PointCloud back = from_msg(m);
  EXPECT_EQ(back.frame_id, cloud.frame_id);
  EXPECT_EQ(back.stamp_ns, cloud.stamp_ns);
  EXPECT_EQ(back.seq, cloud.seq);
  EXPECT_EQ(back.sensor_origin, cloud.sensor_origin);
  EXPECT_EQ(back.points, cloud.points);
  EXPECT_EQ(back.intensity, cloud.intensity);
}

TEST(Convert, MalformedPointCloudMessagesAreRejected) {
  msg::PointCloud m;
  m.xyz({1.0f, 2.0f});
  EXPECT_THROW(from_msg(m), std::invalid_argument);
  m.xyz({1.0f, 2.0f, 3.0f});
  m.intensity({1.0f, 2.0f});
  EXPECT_THROW(from_msg(m), std::invalid_argument);
}

TEST(Convert, TrajectoryRoundTrip) {
  Trajectory t;
  for (int i = 0; i < 4; ++i) {
    t.push_back({1000 + i, Eigen::Isometry3d(Eigen::Translation3d(i, 2 * i, 0) * Eigen::AngleAxisd(0.1 * i, Eigen::Vector3d::UnitZ()))});
  }
  const msg::Trajectory m = to_msg(t, "r1", "map", 99);
  EXPECT_EQ(m.header().frame_id(), "map");
  const Trajectory back = from_msg(m);
  ASSERT_EQ(back.size(), t.size());
  for (std::size_t i = 0; i < t.size(); ++i) {
    EXPECT_EQ(back[i].stamp_ns, t[i].stamp_ns);
    EXPECT_TRUE(back[i].T_frame_body.isApprox(t[i].T_frame_body, 1e-12));
  }
}

TEST(Convert, PickSlotsRoundTripIsExact) {
  std::vector<PickSlot> slots(2);
  slots[0].id = "R01-left-1";
  slots[0].rack = "R01";
  slots[0].side = "left";
  slots[0].center_m = {1.25, -3.5, 0.0};
  slots[0].yaw_rad = 0.3;
  slots[0].score = 0.75;
  slots[1].id = "R01-right-1";
  slots[1].rack = "R01";
  slots[1].side = "right";
  slots[1].center_m = {2.0, 4.0, 0.125};
  slots[1].along_m = 1.0;
  slots[1].depth_m = 1.1;
  slots[1].in_production = false;
  msg::PickSlots m;
  to_msg(slots, "robot3", 77, m);
  EXPECT_EQ(m.robot_id(), "robot3");
  EXPECT_EQ(m.header().stamp_ns(), 77);
  EXPECT_EQ(m.header().frame_id(), "map");
  const std::vector<PickSlot> back = from_msg(m);
  ASSERT_EQ(back.size(), slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) {
    EXPECT_EQ(back[i].id, slots[i].id);
    EXPECT_EQ(back[i].rack, slots[i].rack);
    EXPECT_EQ(back[i].side, slots[i].side);
    EXPECT_EQ(back[i].center_m, slots[i].center_m);
    EXPECT_EQ(back[i].yaw_rad, slots[i].yaw_rad);
    EXPECT_EQ(back[i].along_m, slots[i].along_m);
    EXPECT_EQ(back[i].depth_m, slots[i].depth_m);
    EXPECT_EQ(back[i].in_production, slots[i].in_production);
    EXPECT_EQ(back[i].score, slots[i].score);
  }
}

TEST(Convert, PickSlotsThatCouldNotBeWrittenAreRejected) {
  std::vector<PickSlot> slots(1);
  slots[0].id = "a";
  msg::PickSlots m;
  to_msg(slots, "r1", 1, m);
  m.slots()[0].depth(0.0);
  EXPECT_THROW(from_msg(m), std::invalid_argument);
  to_msg({slots[0], slots[0]}, "r1", 1, m);
  EXPECT_THROW(from_msg(m), std::invalid_argument) << "duplicate id";
  to_msg(slots, "r1", 1, m);
  m.slots()[0].x(std::nan(""));
  EXPECT_THROW(from_msg(m), std::invalid_argument);
  to_msg(slots, "r1", 1, m);
  m.header().frame_id("odom");
  EXPECT_THROW(from_msg(m), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::runtime
