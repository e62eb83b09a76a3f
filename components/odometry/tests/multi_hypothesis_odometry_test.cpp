#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <vector>

#include "semmap/odometry/multi_hypothesis_odometry.hpp"

namespace semmap::odometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d planar_T(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

struct Segment {
  Eigen::Vector2d a, b;
};

// An asymmetric room with a few walls inside.
const std::vector<Segment>& room() {
  static const std::vector<Segment> walls = {
      {{-8, -5}, {9, -5}}, {{9, -5}, {9, 4}},  {{9, 4}, {-8, 6}}, {{-8, 6}, {-8, -5}},
      {{-3, -1}, {2, -1}}, {{2, -1}, {2, 3}}, {{5, 1}, {7, 3}},  {{-6, 2}, {-4, 4}}};
  return walls;
}

// A 2D laser of 181 beams over 180 deg at T_world_sensor: the nearest wall along each beam.
PointCloud laser_scan(const Eigen::Isometry3d& T_world_sensor) {
  PointCloud scan;
  const Eigen::Vector2d origin = T_world_sensor.translation().head<2>();
  const double yaw = yaw_of(T_world_sensor);
  for (int k = 0; k <= 180; ++k) {
    const double bearing = (k - 90) * kPi / 180.0;
    const Eigen::Vector2d d(std::cos(yaw + bearing), std::sin(yaw + bearing));
    double nearest = std::numeric_limits<double>::infinity();
    for (const Segment& s : room()) {
      const Eigen::Vector2d e = s.b - s.a;
      const double denom = d.x() * e.y() - d.y() * e.x();
      if (std::abs(denom) < 1e-12) continue;
      const Eigen::Vector2d w = s.a - origin;
      const double t = (w.x() * e.y() - w.y() * e.x()) / denom;  // along the beam
      const double u = (w.x() * d.y() - w.y() * d.x()) / denom;  // along the wall
      if (t > 0 && u >= 0 && u <= 1) nearest = std::min(nearest, t);
    }
    if (nearest > 20.0) continue;
    scan.points.emplace_back(static_cast<float>(nearest * std::cos(bearing)), static_cast<float>(nearest * std::sin(bearing)), 0.f);
  }
  return scan;
}

// A sparse log's motion: ~0.8 m or ~25 deg between scans, a turn on the spot included.
std::vector<Eigen::Isometry3d> route() {
  std::vector<Eigen::Isometry3d> poses;
  double x = -6.0, y = -3.0, yaw = 0.2;
  const double steps[][2] = {{0.8, 0.0}, {0.8, 0.1}, {0.8, 0.0}, {0.0, 0.45}, {0.0, 0.45}, {0.7, 0.0}, {0.8, 0.1},
                             {0.8, 0.2}, {0.6, 0.3}, {0.8, 0.0}, {0.5, -0.4}, {0.8, 0.0}};
  poses.push_back(planar_T(x, y, yaw));
  for (const auto& s : steps) {
    yaw += s[1];
    x += s[0] * std::cos(yaw);
    y += s[0] * std::sin(yaw);
    poses.push_back(planar_T(x, y, yaw));
  }
  return poses;
}

// The 2D laser defaults' odometry (mapping's planar_laser_defaults).
LidarOdometryOptions planar_laser() {
  LidarOdometryOptions o;
  o.registration.planar = true;
  o.registration.min_points_per_cell = 3;
  o.voxel_m = 0.0;
  o.min_range_m = 0.1;
  o.keyframe_translation_m = 0.5;
  o.local_map_keyframes = 10;
  o.prior_sigma_translation_m = 0.3;
  o.prior_sigma_rotation_rad = 0.2;
  o.correlative_2d = true;
  o.correlative.window_xy_m = 3.0;
  o.correlative.window_yaw_rad = 100.0 * kPi / 180.0;
  o.correlative.free_space_penalty = 0.5;
  return o;
}

// Largest position error of T_odom_sensor against the route (both start at the first pose).
double worst_error_m(const std::vector<DecidedStep>& steps, const std::vector<Eigen::Isometry3d>& truth) {
  double worst = 0.0;
  for (const DecidedStep& d : steps) {
    const Eigen::Isometry3d T_true = truth.front().inverse() * truth[d.scan_index];
    worst = std::max(worst, (d.step.T_odom_sensor.translation() - T_true.translation()).norm());
  }
  return worst;
}

TEST(MultiHypothesisOdometry, OneHypothesisIsTheGreedyOdometryWithoutDelay) {
  const auto truth = route();
  LidarOdometry greedy(planar_laser());
  MultiHypothesisOdometry one(planar_laser(), MultiHypothesisOptions{});
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const PointCloud scan = laser_scan(truth[i]);
    const OdometryStep expected = greedy.process(scan);
    const std::vector<DecidedStep> decided = one.process(scan);
    ASSERT_EQ(decided.size(), 1u) << "scan " << i;
    EXPECT_EQ(decided[0].scan_index, i);
    EXPECT_TRUE(decided[0].step.T_odom_sensor.isApprox(expected.T_odom_sensor, 1e-12)) << "scan " << i;
    EXPECT_EQ(decided[0].step.keyframe.has_value(), expected.keyframe.has_value()) << "scan " << i;
  }
  EXPECT_TRUE(one.finish().empty());
  EXPECT_EQ(one.counts().branches, 0u);
}

// Every second answer starts a branch: the branches that took a wrong pose match the following
// scans worse and are dropped; every scan is handed out once, in order, at most
// decision_lag_scans late, and the route is followed as well as by the greedy odometry.
TEST(MultiHypothesisOdometry, BranchesThatFitWorseAreDroppedAndEveryScanIsDecidedOnce) {
  const auto truth = route();
  MultiHypothesisOptions options;
  options.max_hypotheses = 4;
  options.branch_margin = 1.0;  // any second answer branches
  options.prune_margin = 5.0;   // and survives as long as it is among the best four
  options.decision_lag_scans = 3;
  MultiHypothesisOdometry odometry(planar_laser(), options);
  LidarOdometry greedy(planar_laser());
  std::vector<DecidedStep> decided, greedy_steps;
  for (std::size_t i = 0; i < truth.size(); ++i) {
    const PointCloud scan = laser_scan(truth[i]);
    greedy_steps.push_back({i, greedy.process(scan)});
    for (DecidedStep& d : odometry.process(scan)) decided.push_back(std::move(d));
    EXPECT_LE(i + 1 - decided.size(), static_cast<std::size_t>(options.decision_lag_scans)) << "scan " << i;
    EXPECT_LE(odometry.hypotheses(), 4u);
  }
  for (DecidedStep& d : odometry.finish()) decided.push_back(std::move(d));
  ASSERT_EQ(decided.size(), truth.size());
  for (std::size_t i = 0; i < decided.size(); ++i) EXPECT_EQ(decided[i].scan_index, i);
  EXPECT_GE(odometry.counts().branches, truth.size() - 2);
  EXPECT_GT(odometry.counts().most_hypotheses, 1u);
  EXPECT_EQ(odometry.hypotheses(), 1u);  // finish() leaves the best
  const double greedy_error = worst_error_m(greedy_steps, truth);
  EXPECT_LT(greedy_error, 0.1);  // the room is unambiguous: the greedy odometry is right
  EXPECT_LT(worst_error_m(decided, truth), greedy_error + 0.02);
  // Keyframes form one chain: ids increase by one, whichever branch they came from.
  std::uint64_t next_id = 0;
  for (const DecidedStep& d : decided) {
    if (d.step.keyframe) {
      EXPECT_EQ(d.step.keyframe->id, next_id++);
    }
  }
  EXPECT_EQ(next_id, odometry.keyframe_count());
}

// A robot turns on the spot faster and faster (0.15 rad more each scan), then stops: the
// constant-velocity guess is a whole turn (0.75 rad) off. With a yaw window of 0.3 rad only the
// search around the last pose (the still seed) can find the stop, and its answer branches and wins.
TEST(MultiHypothesisOdometry, StillSeedFindsTheStopAfterAFastTurn) {
  std::vector<Eigen::Isometry3d> truth = {planar_T(-6, -3, 0.0)};
  double yaw = 0.0;
  for (double turn : {0.15, 0.3, 0.45, 0.6, 0.75, 0.0, 0.0}) truth.push_back(planar_T(-6, -3, yaw += turn));
  LidarOdometryOptions odometry = planar_laser();
  odometry.correlative.window_yaw_rad = 0.3;
  MultiHypothesisOptions options;
  options.max_hypotheses = 3;
  const auto run = [&](double still_seed_turn_rad) {
    odometry.still_seed_turn_rad = still_seed_turn_rad;
    MultiHypothesisOdometry mht(odometry, options);
    std::vector<DecidedStep> decided;
    for (const Eigen::Isometry3d& T : truth) {
      for (DecidedStep& d : mht.process(laser_scan(T))) decided.push_back(std::move(d));
    }
    for (DecidedStep& d : mht.finish()) decided.push_back(std::move(d));
    EXPECT_EQ(decided.size(), truth.size());
    return decided;
  };
  const auto yaw_error_at_stop = [&](const std::vector<DecidedStep>& decided) {
    const Eigen::Isometry3d T_true = truth.front().inverse() * truth[6];
    return std::abs(yaw_of(T_true.inverse() * decided.at(6).step.T_odom_sensor));
  };
  EXPECT_GT(yaw_error_at_stop(run(0.0)), 0.3);  // off: the search cannot reach the stop
  EXPECT_LT(yaw_error_at_stop(run(20.0 * kPi / 180.0)), 0.02);
}

TEST(MultiHypothesisOptions, ValidateNamesTheField) {
  EXPECT_FALSE(MultiHypothesisOptions{}.Validate());
  MultiHypothesisOptions o;
  o.max_hypotheses = 0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "max_hypotheses");
  o = {};
  o.decision_lag_scans = 0;
  EXPECT_EQ(o.Validate()->field, "decision_lag_scans");
  o = {};
  o.candidates.count = 0;
  EXPECT_EQ(o.Validate()->field, "candidates.count");
  o = {};
  o.prune_margin = 0.0;
  EXPECT_EQ(o.Validate()->field, "prune_margin");
  EXPECT_THROW(MultiHypothesisOdometry(planar_laser(), o), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::odometry
