#include "semmap/runtime/convert.hpp"

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace semmap::runtime
