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


// ---------------------------------------------------------------------------------------------
// Hand-computed cases of evaluate_trajectory (semmap eval-trajectory's numbers).

PoseStamped planar_pose(std::int64_t stamp_ns, double x, double y, double yaw) {
  PoseStamped p;
  p.stamp_ns = stamp_ns;
  p.T_frame_body.translation() = Eigen::Vector3d(x, y, 0.0);
  p.T_frame_body.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return p;
}

// A 2 m square walked anticlockwise from (-1, -1): corners and mid-sides, 8 poses 1 s apart,
// centred on the origin, each heading along its side.
Trajectory square() {
  const double xy[8][3] = {{-1, -1, 0}, {0, -1, 0}, {1, -1, M_PI / 2}, {1, 0, M_PI / 2},
                           {1, 1, M_PI},  {0, 1, M_PI}, {-1, 1, -M_PI / 2}, {-1, 0, -M_PI / 2}};
  Trajectory t;
  for (int i = 0; i < 8; ++i) t.push_back(planar_pose(std::int64_t{i} * 1'000'000'000, xy[i][0], xy[i][1], xy[i][2]));
  return t;
}

TEST(TrajectoryEvaluation, SquareMovedByAYawAndAShiftHasZeroAteAfterSe2Alignment) {
  const Trajectory reference = square();
  Eigen::Isometry3d T_est_ref = Eigen::Isometry3d::Identity();
  T_est_ref.linear() = Eigen::AngleAxisd(0.9, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T_est_ref.translation() = Eigen::Vector3d(3.0, -4.0, 0.0);
  Trajectory estimate = reference;
  for (auto& p : estimate) p.T_frame_body = T_est_ref * p.T_frame_body;

  const TrajectoryEvaluation r = evaluate_trajectory(estimate, reference);
  EXPECT_EQ(r.alignment, TrajectoryAlignment::kSE2);
  EXPECT_EQ(r.alignment_reason, "both trajectories are planar");
  EXPECT_EQ(r.match.used, PoseMatching::kStamp);
  EXPECT_EQ(r.match.pairs.size(), 8u);
  EXPECT_EQ(r.ate.translation_m.count, 8u);
  EXPECT_LT(r.ate.translation_m.max, 1e-12);
  EXPECT_LT((r.ate.T_reference_estimate.matrix() - T_est_ref.inverse().matrix()).cwiseAbs().maxCoeff(), 1e-12);
  // The relative motions are frame-free: no error at all.
  EXPECT_EQ(r.rpe_consecutive.translation_m.count, 7u);
  EXPECT_LT(r.rpe_consecutive.translation_m.max, 1e-12);
  EXPECT_LT(r.rpe_consecutive.rotation_deg.max, 1e-6);

  TrajectoryEvaluationOptions se3;
  se3.alignment = TrajectoryAlignment::kSE3;
  const TrajectoryEvaluation r3 = evaluate_trajectory(estimate, reference, se3);
  EXPECT_EQ(r3.alignment, TrajectoryAlignment::kSE3);
  EXPECT_EQ(r3.alignment_reason, "asked");
  EXPECT_LT(r3.ate.translation_m.max, 1e-9);
}

TEST(TrajectoryEvaluation, OnePoseOffsetRadiallyGivesTheHandComputedAte) {
  // Pose 2 (the corner (1, -1)) moved 0.8 m outward, along its centred position: the fitted turn
  // stays 0 (sum of a_i x b_i = a_2 x d = 0) and the shift is d / 8, so that pose is 0.7 m off and
  // the seven others 0.1 m. rmse = sqrt((0.7^2 + 7 * 0.1^2) / 8) = sqrt(0.07), mean = 1.4 / 8.
  const Trajectory reference = square();
  Trajectory estimate = reference;
  estimate[2].T_frame_body.translation() += 0.8 * Eigen::Vector3d(1, -1, 0).normalized();
  for (const TrajectoryAlignment alignment : {TrajectoryAlignment::kSE2, TrajectoryAlignment::kSE3}) {
    TrajectoryEvaluationOptions options;
    options.alignment = alignment;
    const TrajectoryEvaluation r = evaluate_trajectory(estimate, reference, options);
    EXPECT_NEAR(r.ate.translation_m.rmse, std::sqrt(0.07), 1e-12);
    EXPECT_NEAR(r.ate.translation_m.mean, 0.175, 1e-12);
    EXPECT_NEAR(r.ate.translation_m.median, 0.1, 1e-12);
    EXPECT_NEAR(r.ate.translation_m.max, 0.7, 1e-12);
    EXPECT_NEAR(r.ate.T_reference_estimate.translation().norm(), 0.1, 1e-12);
  }
}

TEST(TrajectoryEvaluation, RpeOfAKnownPerStepError) {
  // Reference: 1 m steps straight ahead. Estimate: every step is 1 m ahead, 0.05 m left and 2 deg
  // left, so each consecutive relative pose is off by exactly (0, 0.05) m and 2 deg; pairs 5 m of
  // path apart are off by 10 deg and by sum_k Rz(2k deg) (1, 0.05) - (5, 0), k = 0..4.
  const double step_yaw = 2.0 * M_PI / 180.0;
  Trajectory reference, estimate;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d step = Eigen::Isometry3d::Identity();
  step.translation() = Eigen::Vector3d(1.0, 0.05, 0.0);
  step.linear() = Eigen::AngleAxisd(step_yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  for (int i = 0; i <= 10; ++i) {
    reference.push_back(planar_pose(std::int64_t{i} * 100'000'000, i, 0.0, 0.0));
    estimate.push_back({std::int64_t{i} * 100'000'000, T});
    T = T * step;
  }
  const TrajectoryEvaluation r = evaluate_trajectory(estimate, reference);
  EXPECT_EQ(r.rpe_consecutive.translation_m.count, 10u);
  EXPECT_NEAR(r.rpe_consecutive.translation_m.mean, 0.05, 1e-12);
  EXPECT_NEAR(r.rpe_consecutive.translation_m.max, 0.05, 1e-12);
  EXPECT_NEAR(r.rpe_consecutive.rotation_deg.mean, 2.0, 1e-9);
  EXPECT_NEAR(r.rpe_consecutive.rotation_deg.median, 2.0, 1e-9);

  Eigen::Vector2d over_5m(-5.0, 0.0);
  for (int k = 0; k < 5; ++k) over_5m += Eigen::Rotation2Dd(k * step_yaw) * Eigen::Vector2d(1.0, 0.05);
  EXPECT_EQ(r.rpe_delta.translation_m.count, 6u);  // pairs (0, 5) .. (5, 10)
  EXPECT_NEAR(r.rpe_delta.translation_m.mean, over_5m.norm(), 1e-12);
  EXPECT_NEAR(r.rpe_delta.translation_m.max, over_5m.norm(), 1e-12);
  EXPECT_NEAR(r.rpe_delta.rotation_deg.mean, 10.0, 1e-9);
}

TEST(TrajectoryEvaluation, StatsOfAnEvenCountTakeTheMiddleTwoForTheMedian) {
  // Steps 1.1, 1.2, 1.3, 1.4 m against 1 m: per-step errors 0.1 .. 0.4 m.
  Trajectory reference, estimate;
  double x = 0.0;
  for (int i = 0; i <= 4; ++i) {
    reference.push_back(planar_pose(std::int64_t{i} * 100'000'000, i, 0.0, 0.0));
    estimate.push_back(planar_pose(std::int64_t{i} * 100'000'000, x, 0.0, 0.0));
    x += 1.0 + 0.1 * (i + 1);
  }
  const ErrorStats s = evaluate_trajectory(estimate, reference).rpe_consecutive.translation_m;
  EXPECT_EQ(s.count, 4u);
  EXPECT_NEAR(s.median, 0.25, 1e-12);
  EXPECT_NEAR(s.mean, 0.25, 1e-12);
  EXPECT_NEAR(s.rmse, std::sqrt(0.075), 1e-12);
  EXPECT_NEAR(s.max, 0.4, 1e-12);
}

TEST(TrajectoryEvaluation, StampProblemsAreNamed) {
  Trajectory t = square();  // stamps 0, 1, .. 7 s: a first stamp of 0 is fine
  EXPECT_FALSE(stamp_problem(t).has_value());
  Trajectory zeros = t;
  for (auto& p : zeros) p.stamp_ns = 0;
  EXPECT_EQ(stamp_problem(zeros).value_or(""), "all 8 stamps are 0");
  Trajectory two = t;  // csail-like: stamps printed with too few digits
  for (std::size_t i = 0; i < two.size(); ++i) two[i].stamp_ns = i < 5 ? 1'000'000'000 : 2'000'000'000;
  EXPECT_EQ(stamp_problem(two).value_or(""), "2 distinct stamps for 8 poses");
  Trajectory back = t;
  std::swap(back[3].stamp_ns, back[4].stamp_ns);
  EXPECT_EQ(stamp_problem(back).value_or(""), "the stamps decrease at pose 5 of 8 (3 s after 4 s)");
}

TEST(TrajectoryEvaluation, MatchingByOrderOrByStamp) {
  const Trajectory reference = square();
  // The estimate's stamps run 0.5 s late: none is within 1 ms of a reference stamp, but pose i is
  // pose i.
  Trajectory late = reference;
  for (auto& p : late) p.stamp_ns += 500'000'000;
  EXPECT_TRUE(match_poses(late, reference, PoseMatching::kStamp, 1'000'000).pairs.empty());
  const PoseMatch by_order = match_poses(late, reference, PoseMatching::kOrder, 1'000'000);
  EXPECT_EQ(by_order.used, PoseMatching::kOrder);
  ASSERT_EQ(by_order.pairs.size(), 8u);
  EXPECT_EQ(by_order.pairs[5], (std::pair<std::size_t, std::size_t>(5, 5)));
  EXPECT_EQ(by_order.reason, "by order (pose i with pose i, 8 pairs): asked");
  TrajectoryEvaluationOptions order;
  order.matching = PoseMatching::kOrder;
  EXPECT_LT(evaluate_trajectory(late, reference, order).ate.translation_m.max, 1e-12);
  EXPECT_THROW(evaluate_trajectory(late, reference), std::invalid_argument);  // by stamp: nothing matched

  // One estimate pose missing: by stamp pairs the rest correctly; by order cannot.
  Trajectory gap = reference;
  gap.erase(gap.begin() + 3);
  const PoseMatch automatic = match_poses(gap, reference, PoseMatching::kAuto, 1'000'000);
  EXPECT_EQ(automatic.used, PoseMatching::kStamp);
  EXPECT_EQ(automatic.reason, "by stamp (nearest within 1 ms, 7 of 7 estimate poses matched): the stamps increase strictly");
  EXPECT_EQ(automatic.pairs[3], (std::pair<std::size_t, std::size_t>(3, 4)));
  EXPECT_LT(evaluate_trajectory(gap, reference).ate.translation_m.max, 1e-12);
  EXPECT_THROW(match_poses(gap, reference, PoseMatching::kOrder, 1'000'000), std::invalid_argument);
}

TEST(TrajectoryEvaluation, RepeatedOrZeroStampsChooseMatchingByOrder) {
  const Trajectory truth = square();
  Trajectory reference = truth;  // orebro-like: every stamp 0
  for (auto& p : reference) p.stamp_ns = 0;
  Trajectory estimate = truth;
  estimate[6].T_frame_body.translation().x() += 0.3;
  const TrajectoryEvaluation r = evaluate_trajectory(estimate, reference);
  EXPECT_EQ(r.match.used, PoseMatching::kOrder);
  EXPECT_EQ(r.match.reason,
            "by order (pose i with pose i, 8 pairs): the reference's stamps cannot be trusted (all 8 stamps are 0) "
            "and both have 8 poses");
  // By stamp every estimate pose would be paired with reference pose 0.
  const PoseMatch by_stamp = match_poses(estimate, reference, PoseMatching::kStamp, 1'000'000);
  EXPECT_EQ(by_stamp.pairs.size(), 1u);  // only the estimate's stamp 0 is within 1 ms
  EXPECT_EQ(by_stamp.pairs[0].second, 0u);

  // Repeated stamps in both, different counts: pose i is not pose i, so by stamp, and said so.
  Trajectory same = estimate;
  for (auto& p : same) p.stamp_ns = 0;
  EXPECT_EQ(match_poses(same, reference, PoseMatching::kAuto, 1'000'000).reason,
            "by order (pose i with pose i, 8 pairs): the stamps of both cannot be trusted (all 8 stamps are 0 in each) "
            "and both have 8 poses");
  Trajectory shorter(estimate.begin(), estimate.end() - 1);
  for (auto& p : shorter) p.stamp_ns = 0;
  const PoseMatch differ = match_poses(shorter, reference, PoseMatching::kAuto, 1'000'000);
  EXPECT_EQ(differ.used, PoseMatching::kStamp);
  EXPECT_NE(differ.reason.find("the stamps of both cannot be trusted (estimate: all 7 stamps are 0; reference: all 8 "
                               "stamps are 0) but the counts differ (7 estimate and 8 reference poses)"),
            std::string::npos)
      << differ.reason;
}

TEST(TrajectoryEvaluation, ATiltedOrClimbingTrajectoryIsAlignedInSe3) {
  // A helix (rising 0.2 m a pose), seen from a frame tilted 30 deg about x: SE(3) recovers it, a
  // yaw-only fit cannot.
  Trajectory reference;
  for (int i = 0; i < 12; ++i) {
    PoseStamped p = planar_pose(std::int64_t{i} * 100'000'000, 2 * std::cos(0.5 * i), 2 * std::sin(0.5 * i), 0.5 * i);
    p.T_frame_body.translation().z() = 0.2 * i;
    reference.push_back(p);
  }
  EXPECT_FALSE(is_planar(reference));
  EXPECT_TRUE(is_planar(square()));
  Eigen::Isometry3d tilt = Eigen::Isometry3d::Identity();
  tilt.linear() = Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitX()).toRotationMatrix();
  tilt.translation() = Eigen::Vector3d(1, 2, 3);
  Trajectory estimate = reference;
  for (auto& p : estimate) p.T_frame_body = tilt * p.T_frame_body;
  const TrajectoryEvaluation r = evaluate_trajectory(estimate, reference);
  EXPECT_EQ(r.alignment, TrajectoryAlignment::kSE3);
  EXPECT_EQ(r.alignment_reason, "the estimate is not planar (its height or tilt varies)");
  EXPECT_LT(r.ate.translation_m.max, 1e-9);
  TrajectoryEvaluationOptions se2;
  se2.alignment = TrajectoryAlignment::kSE2;
  EXPECT_GT(evaluate_trajectory(estimate, reference, se2).ate.translation_m.rmse, 0.1);
}

TEST(TrajectoryEvaluation, OptionsAreValidated) {
  TrajectoryEvaluationOptions o;
  EXPECT_FALSE(o.Validate().has_value());
  o.rpe_delta_m = 0.0;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->field, "rpe_delta_m");
  o = {};
  o.stamp_tolerance_ns = -1;
  EXPECT_EQ(o.Validate().value_or(OptionError{}).field, "stamp_tolerance_ns");
  EXPECT_THROW(evaluate_trajectory(square(), square(), o), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::mapping
