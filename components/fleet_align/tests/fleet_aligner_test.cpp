#include "semmap/fleet_align/fleet_aligner.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "sim_keyframes.hpp"

namespace semmap::fleet_align {
namespace {

using testing::keyframes_at;
using testing::level_transform;
using testing::load_world;
using testing::route_poses;

constexpr double kDeg = M_PI / 180.0;

void add_all(FleetAligner& aligner, const std::string& robot, std::vector<AlignmentKeyframe> keyframes) {
  for (auto& k : keyframes) aligner.add_keyframe(robot, std::move(k));
}

void print(const AlignmentReport& r) {
  std::printf("%s (match %.0f ms, optimise %.0f ms)\n", r.reason.c_str(), r.match_ms,
              r.optimize_ms);
}

// Robot a drives the first aisle of coop_like and turns into the second (70 keyframes, 1 m apart);
// robot b drives the same stretch the other way, 0.5 m off a's keyframes, and its map frame is
// rotated by 40 deg and shifted by (12, -7) m from a's.
TEST(FleetAligner, RecoversAKnownFrameFromTheSimulatedWarehouse) {
  const sim::BuiltWorld world = load_world("coop_like");
  const Eigen::Isometry3d T_b_world = level_transform(12.0, -7.0, 40.0 * kDeg);
  const FleetAlignOptions defaults;
  FleetAligner aligner(defaults);
  add_all(aligner, "a", keyframes_at(world, route_poses(world, 0.0, 70.0, 1.0, false), Eigen::Isometry3d::Identity(), 1));
  add_all(aligner, "b", keyframes_at(world, route_poses(world, 10.5, 60.5, 2.0, true), T_b_world, 2));
  const AlignmentOutcome outcome = aligner.align("a", "b");
  print(outcome.report);
  ASSERT_EQ(outcome.report.status, AlignmentStatus::kAligned) << outcome.report.reason;
  ASSERT_TRUE(outcome.alignment);
  const Alignment& alignment = *outcome.alignment;
  const Eigen::Isometry3d error = T_b_world * alignment.T_fleet_robot;  // identity when T_a_b = inv(T_b_world)
  const double error_m = error.translation().norm();
  const double error_deg = std::abs(yaw_of(error)) / kDeg;
  const Eigen::Isometry3d cluster_error = T_b_world * alignment.T_fleet_robot_cluster;
  std::printf("T_a_b error: joint %.3f m %.3f deg, cluster mean %.3f m %.3f deg, %zu inter-robot edges\n", error_m,
              error_deg, cluster_error.translation().norm(), std::abs(yaw_of(cluster_error)) / kDeg,
              alignment.inter_robot_edges);
  EXPECT_GE(outcome.report.best_cluster_places, 3u);
  // D2D on these simulated keyframe pairs is good to a few cm and ~0.1 deg (registration tests);
  // the frame is an average over the consistent pairs, 30 m or more from a's origin, where 0.1 deg
  // is 5 cm: 0.15 m and 0.3 deg leave room and are far below one bay (1.8 m) or 2 deg.
  EXPECT_LT(error_m, 0.15);
  EXPECT_LT(error_deg, 0.3);
  // Every keyframe of b lands on its true pose in a's frame.
  ASSERT_EQ(alignment.T_fleet_keyframes_robot.size(), aligner.keyframes("b"));
  const auto truth_b = route_poses(world, 10.5, 60.5, 2.0, true);
  double worst_m = 0.0;
  for (std::size_t k = 0; k < truth_b.size(); ++k) {
    worst_m = std::max(worst_m, (alignment.T_fleet_keyframes_robot[k].translation() - truth_b[k].translation()).norm());
  }
  std::printf("worst keyframe of b off its truth by %.3f m\n", worst_m);
  EXPECT_LT(worst_m, 0.25);  // the frame error above, plus its yaw over b's 50 m
  // The reference keeps its frame: its first keyframe is fixed.
  EXPECT_LT((alignment.T_fleet_keyframes_reference.front().translation() - Eigen::Vector3d(3, 2.775, 1.2)).norm(), 1e-9);
}

// Robot b is in another building (two_halls): no frame may be accepted, and the report says why.
TEST(FleetAligner, DoesNotAlignRobotsInDifferentWorlds) {
  const sim::BuiltWorld coop = load_world("coop_like");
  const sim::BuiltWorld halls = load_world("two_halls");
  const FleetAlignOptions defaults;
  FleetAligner aligner(defaults);
  add_all(aligner, "a", keyframes_at(coop, route_poses(coop, 0.0, 70.0, 1.0, false), Eigen::Isometry3d::Identity(), 1));
  add_all(aligner, "b", keyframes_at(halls, route_poses(halls, 0.0, 60.0, 2.0, false), Eigen::Isometry3d::Identity(), 3));
  const AlignmentOutcome outcome = aligner.align("a", "b");
  print(outcome.report);
  EXPECT_FALSE(outcome.alignment);
  EXPECT_NE(outcome.report.status, AlignmentStatus::kAligned);
  EXPECT_FALSE(outcome.report.reason.empty());
  EXPECT_GT(outcome.report.registrations, 0u);
}

// Four keyframes of b within 3 m see one place: however well they match, one place is not enough.
TEST(FleetAligner, OnePlaceIsTooFewConsistentMatches) {
  const sim::BuiltWorld world = load_world("coop_like");
  const FleetAlignOptions defaults;
  FleetAligner aligner(defaults);
  add_all(aligner, "a", keyframes_at(world, route_poses(world, 0.0, 40.0, 1.0, false), Eigen::Isometry3d::Identity(), 1));
  add_all(aligner, "b", keyframes_at(world, route_poses(world, 20.5, 23.5, 1.0, false), level_transform(5, 5, 1.0), 2));
  const AlignmentOutcome outcome = aligner.align("a", "b");
  print(outcome.report);
  EXPECT_FALSE(outcome.alignment);
  EXPECT_EQ(outcome.report.status, AlignmentStatus::kTooFewConsistent);
  EXPECT_GT(outcome.report.accepted, 0u);
  EXPECT_EQ(outcome.report.best_cluster_places, 1u);
  EXPECT_NE(outcome.report.reason.find("too few consistent matches"), std::string::npos) << outcome.report.reason;
}

// Robot a drives the second aisle of coop_like, robot b the cross aisle and the third one: aisles
// that look alike, 5 m apart. Pair matches slid onto the other aisle exist (measured: 9 of 21
// accepted, none in the true frame), but they must not make a frame: the invariant is "no wrong
// frame" (not aligned, or aligned within 0.5 m of the truth).
TEST(FleetAligner, NeighbouringAislesDoNotMakeAWrongFrame) {
  const sim::BuiltWorld world = load_world("coop_like");
  const Eigen::Isometry3d T_b_world = level_transform(3, 4, 0.5);
  const FleetAlignOptions defaults;
  FleetAligner aligner(defaults);
  add_all(aligner, "a", keyframes_at(world, route_poses(world, 70.0, 110.0, 1.0, false), Eigen::Isometry3d::Identity(), 1));
  add_all(aligner, "b", keyframes_at(world, route_poses(world, 125.0, 165.0, 2.0, false), T_b_world, 2));
  const AlignmentOutcome outcome = aligner.align("a", "b");
  print(outcome.report);
  EXPECT_GT(outcome.report.accepted, 0u);  // the slid matches are there
  if (outcome.alignment) {
    EXPECT_LT((T_b_world * outcome.alignment->T_fleet_robot).translation().norm(), 0.5);
  }
  EXPECT_FALSE(outcome.report.reason.empty());
}

TEST(FleetAligner, TooFewKeyframesAndBadCallsAreReported) {
  const FleetAlignOptions defaults;
  FleetAligner aligner(defaults);
  AlignmentKeyframe k;
  aligner.add_keyframe("a", k);
  aligner.add_keyframe("b", k);
  const AlignmentOutcome outcome = aligner.align("a", "b");
  EXPECT_EQ(outcome.report.status, AlignmentStatus::kTooFewKeyframes);
  EXPECT_NE(outcome.report.reason.find("a has 1"), std::string::npos) << outcome.report.reason;
  EXPECT_THROW(aligner.add_keyframe("a", k), std::invalid_argument);  // id 0 again
  EXPECT_THROW(aligner.align("a", "a"), std::invalid_argument);
  EXPECT_THROW(aligner.align("a", "nobody"), std::invalid_argument);
  EXPECT_THROW(aligner.set_pose_graph("a", PoseGraph{}), std::invalid_argument);  // 0 vertices for 1 keyframe
}

TEST(FleetAlignOptions, DefaultsAreValidAndBadValuesAreNamed) {
  const FleetAlignOptions defaults;
  EXPECT_FALSE(defaults.Validate());
  FleetAlignOptions o;
  o.cluster.translation_tolerance_m = -1.0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "cluster.translation_tolerance_m");
  o = defaults;
  o.registration.resolutions_m.clear();
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field.rfind("registration.", 0), 0u) << o.Validate()->field;
  o = defaults;
  o.max_ambiguity_ratio = 1.5;
  EXPECT_EQ(o.Validate()->field, "max_ambiguity_ratio");
  try {
    FleetAligner aligner(o);
    FAIL() << "expected invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("max_ambiguity_ratio"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semmap::fleet_align
