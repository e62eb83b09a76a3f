#include "semmap/fleet_align/session_aligner.hpp"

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

// AlignmentKeyframes as the fleet map hands them over: fleet-unique ids from first_id, poses in
// T_odom_sensor.
std::vector<Keyframe> as_fleet_keyframes(const std::vector<AlignmentKeyframe>& in, std::uint64_t first_id) {
  std::vector<Keyframe> out;
  for (const AlignmentKeyframe& a : in) {
    Keyframe k;
    k.id = first_id + a.id;
    k.stamp_ns = a.stamp_ns;
    k.T_odom_sensor = a.T_map_sensor;
    k.cloud = a.cloud;
    out.push_back(std::move(k));
  }
  return out;
}

// The fleet map holds 70 keyframes of the first aisles (fleet frame); a restarted robot's session,
// in a frame turned by 25 deg and shifted by (-8, 14) m, drives the same stretch the other way.
// Its first 3 keyframes see one place (too few); with the rest it is aligned, and each keyframe's
// descriptor was computed once.
TEST(SessionAligner, AlignsAGrowingSessionToTheFleetMapAndComputesEachDescriptorOnce) {
  const sim::BuiltWorld world = load_world("coop_like");
  const std::vector<Keyframe> fleet =
      as_fleet_keyframes(keyframes_at(world, route_poses(world, 0.0, 70.0, 1.0, false), Eigen::Isometry3d::Identity(), 1), 0);
  const Eigen::Isometry3d T_session_world = level_transform(-8.0, 14.0, 25.0 * kDeg);
  const std::vector<Keyframe> session = as_fleet_keyframes(
      keyframes_at(world, route_poses(world, 10.5, 60.5, 2.0, true), T_session_world, 2), 1'000'000);
  ASSERT_GT(session.size(), 20u);

  const FleetAlignOptions defaults;
  SessionAligner aligner(defaults);
  const std::vector<Keyframe> first(session.begin(), session.begin() + 3);
  const AlignmentOutcome early = aligner.align(fleet, first);
  std::printf("first 3: %s\n", early.report.reason.c_str());
  EXPECT_FALSE(early.alignment);
  EXPECT_EQ(aligner.cached_descriptors(), fleet.size() + 3);

  const AlignmentOutcome outcome = aligner.align(fleet, session);
  std::printf("all %zu: %s\n", session.size(), outcome.report.reason.c_str());
  EXPECT_EQ(aligner.cached_descriptors(), fleet.size() + session.size());
  ASSERT_TRUE(outcome.alignment) << outcome.report.reason;
  // T_fleet_sessionmap should be inv(T_session_world); the same bounds as FleetAligner's test.
  const Eigen::Isometry3d error = T_session_world * outcome.alignment->T_fleet_robot;
  std::printf("T_fleet_session error %.3f m %.3f deg\n", error.translation().norm(), std::abs(yaw_of(error)) / kDeg);
  EXPECT_LT(error.translation().norm(), 0.15);
  EXPECT_LT(std::abs(yaw_of(error)) / kDeg, 0.3);
}

// A robot restarted where it stopped: the fleet holds its first 30 m (every metre), the new
// session drives the next 30 m, into what nobody mapped, in a frame the robot's pose at the
// restart defines. By descriptor alone its keyframes find no consistent frame (the pairs are far
// apart); looked for near the last pose (here 0.6 m and 3 deg off: the last keyframe before the
// stop is up to a metre behind), it is aligned. The scans are the system's 0.4 deg ones: at 1 deg
// the aisle's repeating uprights leave D2D half a metre short along the aisle (measured 0.51 m).
TEST(SessionAligner, ARestartedSessionIsFoundNearWhereTheRobotWasLastSeen) {
  const sim::BuiltWorld world = load_world("coop_like");
  const auto truth_fleet = route_poses(world, 0.0, 30.0, 1.0, false);
  const std::vector<Keyframe> fleet =
      as_fleet_keyframes(keyframes_at(world, truth_fleet, Eigen::Isometry3d::Identity(), 1, 0.4), 0);
  const auto truth_session = route_poses(world, 30.6, 60.6, 1.0, false);
  const Eigen::Isometry3d T_session_world = truth_session.front().inverse();  // the first keyframe is the origin
  const std::vector<Keyframe> session =
      as_fleet_keyframes(keyframes_at(world, truth_session, T_session_world, 2, 0.4), 1'000);
  const Eigen::Isometry3d prior = truth_fleet.back() * level_transform(0.0, 0.0, 3.0 * kDeg);

  const FleetAlignOptions defaults;
  SessionAligner aligner(defaults);
  const AlignmentOutcome outcome = aligner.align(fleet, session, prior);
  std::printf("%s\n", outcome.report.reason.c_str());
  ASSERT_TRUE(outcome.alignment) << outcome.report.reason;
  EXPECT_NE(outcome.report.reason.find("near the prior"), std::string::npos) << outcome.report.reason;
  const Eigen::Isometry3d error = T_session_world * outcome.alignment->T_fleet_robot;
  std::printf("T_fleet_session error %.3f m %.3f deg\n", error.translation().norm(), std::abs(yaw_of(error)) / kDeg);
  EXPECT_LT(error.translation().norm(), 0.15);
  EXPECT_LT(std::abs(yaw_of(error)) / kDeg, 0.3);

  // The prior off along the route (the robot drove on before the new pipeline saw its first
  // scan, or its last keyframe was a metre back): measured aligned to 0.063 m from -1.5 to +2 m;
  // at -2 and -3 m a slid frame and the true one both fit (ambiguous, refused); at +3 m the frame
  // found is beyond prior_max_offset_m. Never a wrong frame accepted. The test takes the ends of
  // that envelope (each offset is a whole alignment: seconds under the sanitizers).
  for (double off_m : {-3.0, -1.5, 1.5, 3.0}) {
    const AlignmentOutcome o = aligner.align(fleet, session, truth_session.front() * level_transform(off_m, 0.0, 2.0 * kDeg));
    std::printf("prior %+.1f m along the route: %s\n", off_m, o.report.reason.c_str());
    if (std::abs(off_m) <= 1.5) {
      EXPECT_TRUE(o.alignment) << off_m;
    }
    if (o.alignment) {
      EXPECT_LT((T_session_world * o.alignment->T_fleet_robot).translation().norm(), 0.15) << off_m;
    }
  }
  // Without the prior: no frame, or the right one (never a wrong one).
  const AlignmentOutcome blind = aligner.align(fleet, session);
  std::printf("without the prior: %s\n", blind.report.reason.c_str());
  if (blind.alignment) {
    EXPECT_LT((T_session_world * blind.alignment->T_fleet_robot).translation().norm(), 0.15);
  }

  // Cancelled: ends before the first registration, no frame.
  const AlignmentOutcome cancelled = aligner.align(fleet, session, prior, [] { return true; });
  EXPECT_EQ(cancelled.report.status, AlignmentStatus::kCancelled);
  EXPECT_FALSE(cancelled.alignment);
  EXPECT_EQ(cancelled.report.registrations, 0u);
}

TEST(SessionAligner, AnEmptyFleetOrSessionIsTooFewKeyframes) {
  const FleetAlignOptions defaults;
  SessionAligner aligner(defaults);
  Keyframe k;
  const AlignmentOutcome no_fleet = aligner.align({}, {k});
  EXPECT_EQ(no_fleet.report.status, AlignmentStatus::kTooFewKeyframes);
  EXPECT_NE(no_fleet.report.reason.find("fleet map has none"), std::string::npos) << no_fleet.report.reason;
  const AlignmentOutcome no_session = aligner.align({k}, {});
  EXPECT_NE(no_session.report.reason.find("session has none"), std::string::npos) << no_session.report.reason;
}

}  // namespace
}  // namespace semmap::fleet_align
