#include <gtest/gtest.h>

#include <cmath>

#include "semmap/mapping/trajectory_metrics.hpp"

namespace semmap::mapping {
namespace {

Trajectory straight_line(std::size_t n, double step_m) {
  Trajectory t;
  for (std::size_t i = 0; i < n; ++i) {
    PoseStamped p;
    p.stamp_ns = static_cast<std::int64_t>(i) * 100'000'000;
    p.T_frame_body.translation() = Eigen::Vector3d(step_m * static_cast<double>(i), 0.0, 0.0);
    t.push_back(p);
  }
  return t;
}

TEST(TrajectoryMetrics, AteIsZeroForARigidlyMovedCopyAndSeesAnOffsetPoint) {
  const Trajectory reference = straight_line(20, 0.5);
  Trajectory estimate = reference;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(3, -2, 1);
  for (auto& p : estimate) p.T_frame_body = T * p.T_frame_body;
  const AbsoluteError ate = absolute_trajectory_error(estimate, reference);
  EXPECT_EQ(ate.translation_m.count, 20u);
  EXPECT_LT(ate.translation_m.rmse, 1e-9);
  estimate[7].T_frame_body.translation() += T.linear() * Eigen::Vector3d(0, 1.0, 0.0);
  const AbsoluteError off = absolute_trajectory_error(estimate, reference);
  EXPECT_GT(off.translation_m.max, 0.5);  // the outlier stays visible after the alignment
  EXPECT_THROW(absolute_trajectory_error(Trajectory(estimate.begin(), estimate.begin() + 2), reference),
               std::invalid_argument);
}

TEST(TrajectoryMetrics, PlanarAlignmentRecoversYawAndShiftAndNeverTilts) {
  // An L-shaped route (a straight line leaves yaw undetermined), moved by a yaw and a shift.
  Trajectory reference = straight_line(10, 0.5);
  for (std::size_t i = 0; i < 10; ++i) {
    PoseStamped p;
    p.stamp_ns = static_cast<std::int64_t>(10 + i) * 100'000'000;
    p.T_frame_body.translation() = Eigen::Vector3d(4.5, 0.5 * static_cast<double>(i + 1), 1.2);
    reference.push_back(p);
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(-2.1, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(-7, 4, 0.3);
  Trajectory estimate = reference;
  for (auto& p : estimate) p.T_frame_body = T.inverse() * p.T_frame_body;
  const Eigen::Isometry3d fitted = planar_alignment(estimate, reference);
  EXPECT_LT((fitted.matrix() - T.matrix()).cwiseAbs().maxCoeff(), 1e-9);
  // A height error that grows along the route (odometry drift) stays a height error: the fitted
  // transform still turns about z only.
  for (std::size_t i = 0; i < estimate.size(); ++i) estimate[i].T_frame_body.translation().z() += 0.01 * static_cast<double>(i);
  const Eigen::Isometry3d drifted = planar_alignment(estimate, reference);
  EXPECT_NEAR(drifted.linear()(2, 2), 1.0, 1e-12);
  EXPECT_THROW(planar_alignment(Trajectory(estimate.begin(), estimate.begin() + 1), reference), std::invalid_argument);
}

TEST(TrajectoryMetrics, RpeMeasuresTheRelativeMotionError) {
  const Trajectory reference = straight_line(11, 1.0);
  Trajectory estimate = reference;
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    estimate[i].T_frame_body.translation().x() *= 1.1;  // 10% scale drift
  }
  const RelativeError per_step = relative_pose_error(estimate, reference, 0.0);
  EXPECT_EQ(per_step.translation_m.count, 10u);
  EXPECT_NEAR(per_step.translation_m.mean, 0.1, 1e-9);
  EXPECT_NEAR(per_step.rotation_deg.max, 0.0, 1e-9);
  const RelativeError over_5m = relative_pose_error(estimate, reference, 5.0);
  EXPECT_EQ(over_5m.translation_m.count, 6u);  // pairs (0,5) .. (5,10)
  EXPECT_NEAR(over_5m.translation_m.mean, 0.5, 1e-9);
}

TEST(TrajectoryMetrics, AssociationUsesTheNearestStampWithinTolerance) {
  const Trajectory reference = straight_line(5, 1.0);
  Trajectory estimate = reference;
  estimate[2].stamp_ns += 400'000;     // 0.4 ms: still the same pose
  estimate[3].stamp_ns += 5'000'000;   // 5 ms: beyond the default 1 ms
  const auto pairs = associate(estimate, reference, 1'000'000);
  ASSERT_EQ(pairs.size(), 4u);
  EXPECT_EQ(pairs[2].first, 2u);
  EXPECT_EQ(pairs[2].second, 2u);
  EXPECT_EQ(pairs[3].first, 4u);
}

}  // namespace
}  // namespace semmap::mapping
