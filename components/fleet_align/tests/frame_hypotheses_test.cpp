#include "semmap/fleet_align/frame_hypotheses.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace semmap::fleet_align {
namespace {

Eigen::Isometry3d level(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

FrameHypothesis at(const Eigen::Isometry3d& T, double place_x) {
  return {T, Eigen::Vector3d(place_x, 0, 0)};
}

// Four right matches at places 10 m apart, slightly noisy; three matches slid by one bay (2.7 m)
// all at one place; one stray. The right frame wins on distinct places, not on raw count.
TEST(ClusterHypotheses, DistinctPlacesOutvoteARepeatedSlide) {
  const Eigen::Isometry3d truth = level(10, -4, 0.7);
  std::vector<FrameHypothesis> h;
  h.push_back(at(truth * level(0.05, 0.0, 0.004), 0));
  h.push_back(at(truth * level(-0.04, 0.03, -0.003), 10));
  h.push_back(at(truth * level(0.0, -0.05, 0.002), 20));
  h.push_back(at(truth * level(0.02, 0.02, -0.001), 30));
  for (int i = 0; i < 5; ++i) h.push_back(at(truth * level(2.7, 0.0, 0.0), 50.0 + 0.5 * i));  // one place, 5 slid
  h.push_back(at(level(-30, 8, 2.0), 60));
  const auto clusters = cluster_hypotheses(h, ClusterOptions{});
  ASSERT_EQ(clusters.size(), 3u);
  EXPECT_EQ(clusters[0].distinct_places, 4u);
  EXPECT_EQ(clusters[0].members.size(), 4u);
  EXPECT_EQ(clusters[1].distinct_places, 1u);
  EXPECT_EQ(clusters[1].members.size(), 5u);
  // The mean of the four: their offsets average to (0.0075, 0, 0.0005 rad) in truth's frame.
  const Eigen::Isometry3d error = truth.inverse() * clusters[0].T_a_b;
  EXPECT_LT(error.translation().norm(), 0.02);
  EXPECT_LT(std::abs(yaw_of(error)), 0.001);
}

TEST(ClusterHypotheses, YawIsComparedAcrossTheAngleWrap) {
  std::vector<FrameHypothesis> h = {at(level(0, 0, M_PI - 0.01), 0), at(level(0, 0, -M_PI + 0.01), 10)};
  const auto clusters = cluster_hypotheses(h, ClusterOptions{});
  ASSERT_EQ(clusters.size(), 1u);
  EXPECT_EQ(clusters[0].distinct_places, 2u);
  EXPECT_NEAR(std::abs(yaw_of(clusters[0].T_a_b)), M_PI, 1e-9);
}

// Drift splits the right frame into two clusters 1.2 m apart (beyond the 0.8 m tolerance, within
// twice it); a frame one aisle (5 m) over is the rival.
TEST(RivalCluster, SkipsTheSameFrameSplitByDriftAndFindsAnotherFrame) {
  const Eigen::Isometry3d truth = level(10, -4, 0.7);
  std::vector<FrameHypothesis> h;
  for (int i = 0; i < 4; ++i) h.push_back(at(truth, 10.0 * i));
  for (int i = 0; i < 3; ++i) h.push_back(at(truth * level(1.2, 0, 0), 100.0 + 10.0 * i));
  for (int i = 0; i < 2; ++i) h.push_back(at(truth * level(0, 5, 0), 200.0 + 10.0 * i));
  const auto clusters = cluster_hypotheses(h, ClusterOptions{});
  ASSERT_EQ(clusters.size(), 3u);
  const HypothesisCluster* rival = rival_cluster(clusters, ClusterOptions{});
  ASSERT_NE(rival, nullptr);
  EXPECT_EQ(rival->distinct_places, 2u);
  EXPECT_NEAR((truth.inverse() * rival->T_a_b).translation().y(), 5.0, 1e-9);
  // Only the split frame: no rival.
  h.resize(7);
  EXPECT_EQ(rival_cluster(cluster_hypotheses(h, ClusterOptions{}), ClusterOptions{}), nullptr);
}

TEST(ClusterHypotheses, EmptyInputGivesNoCluster) { EXPECT_TRUE(cluster_hypotheses({}, ClusterOptions{}).empty()); }

TEST(ClusterOptions, DefaultsAreValidAndBadValuesAreNamed) {
  EXPECT_FALSE(ClusterOptions{}.Validate());
  ClusterOptions o;
  o.yaw_tolerance_rad = 0.0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "yaw_tolerance_rad");
}

}  // namespace
}  // namespace semmap::fleet_align
