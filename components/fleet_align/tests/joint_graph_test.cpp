#include "semmap/fleet_align/joint_graph.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "semmap/fleet_align/frame_hypotheses.hpp"

namespace semmap::fleet_align {
namespace {

Eigen::Isometry3d level(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 1.2);
  return T;
}

// Two robots along one 40 m aisle (truth in a's frame), b's own frame rotated and shifted; b's own
// maps are exact. Three exact inter-robot edges, and optionally a fourth slid by one bay.
struct Scene {
  std::vector<Eigen::Isometry3d> truth_a, truth_b, own_b;
  Eigen::Isometry3d T_a_b = level(20, -5, 1.0);
  std::vector<InterRobotEdge> edges;
};

Scene make_scene(PoseGraph::Kind kind, bool slid_edge) {
  Scene s;
  s.T_a_b.translation().z() = kind == PoseGraph::Kind::kSE2 ? 0.0 : 0.3;
  for (int k = 0; k <= 40; ++k) s.truth_a.push_back(level(k, 0, 0));
  for (int k = 0; k <= 40; k += 2) s.truth_b.push_back(level(40.5 - k, 0.3, M_PI));
  if (kind == PoseGraph::Kind::kSE2) {
    for (auto& T : s.truth_a) T.translation().z() = 0;
    for (auto& T : s.truth_b) T.translation().z() = 0;
  }
  for (std::size_t k = 0; k < s.truth_b.size(); ++k) {
    s.own_b.push_back(s.T_a_b.inverse() * s.truth_b[k]);
  }
  Covariance6 c = Covariance6::Identity() * 0.05 * 0.05;
  c.diagonal().tail<3>().setConstant(0.005 * 0.005);
  for (std::size_t kb : {1u, 10u, 19u}) {
    const std::size_t ka = 40 - 2 * kb;
    s.edges.push_back({ka, kb, s.truth_a[ka].inverse() * s.truth_b[kb], c});
  }
  // Slid by one bay (2.7 m along the aisle).
  if (slid_edge) s.edges.push_back({20, 10, level(2.7, 0, 0) * s.truth_a[20].inverse() * s.truth_b[10], c});
  return s;
}

struct Errors {
  double worst_a_m = 0.0, worst_b_m = 0.0, T_a_b_m = 0.0, T_a_b_rad = 0.0;
};

Errors solve(PoseGraph::Kind kind, bool slid_edge) {
  const Scene s = make_scene(kind, slid_edge);
  const PoseGraph a = chain_graph(s.truth_a, kind, 0.05, 0.005);
  const PoseGraph b = chain_graph(s.own_b, kind, 0.05, 0.005);
  pose_graph::OptimizerOptions options;
  options.init = pose_graph::OptimizerOptions::Init::kAsGiven;
  options.robust_loss = true;
  options.refine_se_sync = false;
  // Start 0.5 m and 2 deg off, as a cluster mean might be.
  const JointResult r = optimize_joint(a, b, s.edges, s.T_a_b * level(0.5, -0.3, 0.035), options);
  EXPECT_EQ(r.T_a_keyframes_a.size(), s.truth_a.size());
  EXPECT_EQ(r.T_a_keyframes_b.size(), s.truth_b.size());
  // a's vertex 0 is the gauge: it does not move.
  EXPECT_LT((r.T_a_keyframes_a.front().translation() - s.truth_a.front().translation()).norm(), 1e-9);
  Errors e;
  for (std::size_t k = 0; k < s.truth_a.size(); ++k) {
    e.worst_a_m = std::max(e.worst_a_m, (r.T_a_keyframes_a[k].translation() - s.truth_a[k].translation()).norm());
  }
  for (std::size_t k = 0; k < s.truth_b.size(); ++k) {
    e.worst_b_m = std::max(e.worst_b_m, (r.T_a_keyframes_b[k].translation() - s.truth_b[k].translation()).norm());
  }
  const Eigen::Isometry3d error = s.T_a_b.inverse() * r.T_a_b;
  e.T_a_b_m = error.translation().norm();
  e.T_a_b_rad = std::abs(yaw_of(error));
  return e;
}

void check(PoseGraph::Kind kind) {
  // Consistent edges: the optimum is the truth, reached from 0.5 m / 2 deg off.
  const Errors exact = solve(kind, false);
  EXPECT_LT(exact.worst_a_m, 1e-4);
  EXPECT_LT(exact.worst_b_m, 1e-4);
  EXPECT_LT(exact.T_a_b_m, 1e-4);
  EXPECT_LT(exact.T_a_b_rad, 1e-5);
  // The slid edge's 2.7 m is a 54-sigma residual: under Huber it pulls with the force of a 1-sigma
  // one (0.05 m) against three exact edges and both chains. Measured 0.03 m at worst; without
  // Huber it would drag both maps by a large part of the 2.7 m. 0.1 m is a twentieth of a bay.
  const Errors slid = solve(kind, true);
  EXPECT_LT(slid.worst_a_m, 0.1);
  EXPECT_LT(slid.worst_b_m, 0.1);
  EXPECT_LT(slid.T_a_b_m, 0.1);
  EXPECT_LT(slid.T_a_b_rad, 0.2 * M_PI / 180.0);
}

TEST(OptimizeJoint, AlignsTwoSe3GraphsAndShrugsOffASlidEdge) { check(PoseGraph::Kind::kSE3); }
TEST(OptimizeJoint, AlignsTwoSe2GraphsAndShrugsOffASlidEdge) { check(PoseGraph::Kind::kSE2); }

TEST(OptimizeJoint, RejectsBadInput) {
  const Scene s = make_scene(PoseGraph::Kind::kSE3, true);
  const PoseGraph a = chain_graph(s.truth_a, PoseGraph::Kind::kSE3, 0.05, 0.005);
  const PoseGraph b2 = chain_graph(s.own_b, PoseGraph::Kind::kSE2, 0.05, 0.005);
  const PoseGraph b = chain_graph(s.own_b, PoseGraph::Kind::kSE3, 0.05, 0.005);
  const pose_graph::OptimizerOptions options;
  EXPECT_THROW(optimize_joint(a, b2, s.edges, s.T_a_b, options), std::invalid_argument);
  EXPECT_THROW(optimize_joint(a, b, {}, s.T_a_b, options), std::invalid_argument);
  auto edges = s.edges;
  edges[0].keyframe_b = 999;
  EXPECT_THROW(optimize_joint(a, b, edges, s.T_a_b, options), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::fleet_align
