#include <algorithm>
#include <cmath>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "semmap/core/g2o.hpp"
#include "semmap/pose_graph/initialization.hpp"
#include "semmap/pose_graph/pose_graph_optimizer.hpp"
#include "semmap/pose_graph/se_sync_cost.hpp"

namespace {

using semmap::PoseGraph;
using namespace semmap::pose_graph;

Eigen::Isometry3d se2(double x, double y, double theta) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0.0);
  return T;
}

PoseGraph::Edge edge(int from, int to, const Eigen::Isometry3d& m, const Eigen::MatrixXd& info) {
  PoseGraph::Edge e;
  e.from = from;
  e.to = to;
  e.T_from_to = m;
  e.information = info;
  return e;
}

double angle_between(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) {
  return Eigen::AngleAxisd(a.transpose() * b).angle();
}

TEST(SeSyncObjective, HandComputed2D) {
  PoseGraph g;
  g.kind = PoseGraph::Kind::kSE2;
  g.vertices.resize(2);
  g.vertices[0].id = 0;
  g.vertices[1].id = 1;
  g.vertices[1].T_world_vertex = se2(1.0, 0.0, 0.0);
  const Eigen::Vector3d diag(2.0, 4.0, 5.0);
  g.edges.push_back(edge(0, 1, se2(1.0, 0.5, 0.1), diag.asDiagonal().toDenseMatrix()));
  // kappa = 5, tau = 2 / (1/2 + 1/4) = 8/3; ||I - R(0.1)||_F^2 = 4 (1 - cos 0.1); residual t = (0, -0.5).
  const double expected = 5.0 * 4.0 * (1.0 - std::cos(0.1)) + (8.0 / 3.0) * 0.25;
  EXPECT_NEAR(se_sync_objective(g), expected, 1e-12);
}

TEST(SeSyncObjective, HandComputed3D) {
  PoseGraph g;
  g.kind = PoseGraph::Kind::kSE3;
  g.vertices.resize(2);
  g.vertices[0].id = 0;
  g.vertices[1].id = 1;
  g.vertices[1].T_world_vertex.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  g.vertices[1].T_world_vertex.translation() = Eigen::Vector3d(0, 0, 1);
  Eigen::Isometry3d m = Eigen::Isometry3d::Identity();
  m.translation() = Eigen::Vector3d(0, 0, 1);
  Eigen::Matrix<double, 6, 1> diag;
  diag << 1, 1, 1, 2, 2, 2;
  g.edges.push_back(edge(0, 1, m, diag.asDiagonal().toDenseMatrix()));
  // tau = 3 / 3 = 1, kappa = 3 / (2 * 1.5) = 1; ||Rz(90) - I||_F^2 = 4 (1 - cos 90deg) = 4; translation exact.
  EXPECT_NEAR(se_sync_objective(g), 4.0, 1e-12);
}

// A loop of n poses on a circle (2D) or a helix (3D), odometry plus a loop closure every 5 poses and
// one closing the loop; measurements perturbed by Gaussian noise of sigma_t (m) and sigma_r (rad).
struct Synthetic {
  PoseGraph graph;
  std::vector<Eigen::Isometry3d> truth;
};

Synthetic make_loop(bool planar, int n, double sigma_t, double sigma_r, unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  Synthetic s;
  s.graph.kind = planar ? PoseGraph::Kind::kSE2 : PoseGraph::Kind::kSE3;
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * M_PI * k / n;
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (planar) {
      T = se2(5.0 * std::cos(a), 5.0 * std::sin(a), a + M_PI / 2);
    } else {
      T.linear() = (Eigen::AngleAxisd(a + M_PI / 2, Eigen::Vector3d::UnitZ()) *
                    Eigen::AngleAxisd(0.3 * std::sin(3 * a), Eigen::Vector3d::UnitX()))
                       .toRotationMatrix();
      T.translation() = Eigen::Vector3d(5.0 * std::cos(a), 5.0 * std::sin(a), 0.5 * std::sin(2 * a));
    }
    s.truth.push_back(T);
    PoseGraph::Vertex v;
    v.id = k;
    v.T_world_vertex = T;
    s.graph.vertices.push_back(v);
  }
  const int dim = planar ? 3 : 6;
  Eigen::VectorXd info_diag(dim);
  if (planar) {
    info_diag << 1 / (sigma_t * sigma_t), 1 / (sigma_t * sigma_t), 1 / (sigma_r * sigma_r);
  } else {
    // g2o's rotation coordinates are the quaternion vector, half the angle: sigma_q = sigma_r / 2.
    const double sq = sigma_r / 2;
    info_diag << 1 / (sigma_t * sigma_t), 1 / (sigma_t * sigma_t), 1 / (sigma_t * sigma_t), 1 / (sq * sq), 1 / (sq * sq),
        1 / (sq * sq);
  }
  auto add = [&](int i, int j) {
    Eigen::Isometry3d m = s.truth[static_cast<std::size_t>(i)].inverse() * s.truth[static_cast<std::size_t>(j)];
    Eigen::Isometry3d d = Eigen::Isometry3d::Identity();
    if (planar) {
      d = se2(sigma_t * noise(rng), sigma_t * noise(rng), sigma_r * noise(rng));
    } else {
      const Eigen::Vector3d w(sigma_r * noise(rng), sigma_r * noise(rng), sigma_r * noise(rng));
      if (w.norm() > 0) d.linear() = Eigen::AngleAxisd(w.norm(), w.normalized()).toRotationMatrix();
      d.translation() = Eigen::Vector3d(sigma_t * noise(rng), sigma_t * noise(rng), sigma_t * noise(rng));
    }
    s.graph.edges.push_back(edge(i, j, m * d, info_diag.asDiagonal().toDenseMatrix()));
  };
  for (int k = 0; k + 1 < n; ++k) add(k, k + 1);
  for (int k = 0; k + 5 < n; k += 5) add(k, k + 5);
  add(n - 1, 0);
  return s;
}

void check_loop_recovery(bool planar) {
  const double sigma_t = 0.01, sigma_r = 0.005;
  Synthetic s = make_loop(planar, 40, sigma_t, sigma_r, planar ? 7u : 11u);
  // A bad initial guess: every pose but the anchor (vertex 0) perturbed by 0.3 m and 0.1 rad.
  PoseGraph start = s.graph;
  for (std::size_t k = 1; k < start.vertices.size(); ++k) {
    const double sgn = (k % 2 == 0) ? 1.0 : -1.0;
    Eigen::Isometry3d d = planar ? se2(0.3 * sgn, -0.3, 0.1 * sgn) : Eigen::Isometry3d::Identity();
    if (!planar) {
      d.linear() = Eigen::AngleAxisd(0.1, Eigen::Vector3d(1, sgn, 1).normalized()).toRotationMatrix();
      d.translation() = Eigen::Vector3d(0.3 * sgn, -0.3, 0.2);
    }
    start.vertices[k].T_world_vertex = start.vertices[k].T_world_vertex * d;
  }
  OptimizerOptions options;
  options.init = OptimizerOptions::Init::kAsGiven;
  const OptimizationResult r = optimize(start, options);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(r.final_cost, 1e-3 * r.initial_cost);
  EXPECT_LT(r.final_se_sync, r.initial_se_sync);
  // Tolerance: the estimate's error is the noise propagated along at most ~n/2 = 20 odometry steps
  // between constraints of the loop: sigma_t sqrt(20) ~ 0.045 m plus a lever arm of the heading error
  // (sigma_r sqrt(20) ~ 0.022 rad over <= 5 m radius, reduced by the loop closures). 0.1 m and 0.05 rad
  // are above that and far below the 0.3 m / 0.1 rad perturbation.
  double max_t = 0, max_r = 0;
  for (std::size_t k = 0; k < s.truth.size(); ++k) {
    max_t = std::max(max_t, (r.graph.vertices[k].T_world_vertex.translation() - s.truth[k].translation()).norm());
    max_r = std::max(max_r, angle_between(r.graph.vertices[k].T_world_vertex.linear(), s.truth[k].linear()));
  }
  EXPECT_LT(max_t, 0.1);
  EXPECT_LT(max_r, 0.05);
  // Chordal initialisation reaches the same minimum.
  const OptimizationResult c = optimize(start, OptimizerOptions{});
  EXPECT_NEAR(c.final_se_sync, r.final_se_sync, 1e-6 * r.final_se_sync + 1e-9);
}

TEST(Optimizer, Synthetic2DLoopRecoversTruth) { check_loop_recovery(true); }
TEST(Optimizer, Synthetic3DLoopRecoversTruth) { check_loop_recovery(false); }

TEST(Optimizer, HuberLossLimitsAWrongLoopClosure) {
  Synthetic s = make_loop(true, 40, 0.01, 0.005, 5u);
  // A false loop closure 3 m and 1 rad off, with the same (confident) information as the others.
  s.graph.edges.push_back(edge(2, 22, s.truth[2].inverse() * s.truth[22] * se2(3.0, 0.0, 1.0), s.graph.edges[0].information));
  auto max_error = [&](const OptimizationResult& r) {
    double m = 0;
    for (std::size_t k = 0; k < s.truth.size(); ++k) {
      m = std::max(m, (r.graph.vertices[k].T_world_vertex.translation() - s.truth[k].translation()).norm());
    }
    return m;
  };
  OptimizerOptions plain;
  plain.init = OptimizerOptions::Init::kSpanningTree;
  plain.refine_se_sync = false;  // the SE-Sync stage is not robustified
  OptimizerOptions robust = plain;
  robust.robust_loss = true;
  const double e_plain = max_error(optimize(s.graph, plain));
  const double e_robust = max_error(optimize(s.graph, robust));
  EXPECT_GT(e_plain, 0.3);  // the outlier bends the quadratic solution
  EXPECT_LT(e_robust, 0.5 * e_plain);
}

TEST(Initialization, SpanningTreeComposesEdgesOnlyGraph) {
  PoseGraph g;
  g.kind = PoseGraph::Kind::kSE2;
  for (int id = 0; id < 4; ++id) {
    PoseGraph::Vertex v;
    v.id = id;
    v.has_estimate = false;
    g.vertices.push_back(v);
  }
  const Eigen::Matrix3d info = Eigen::Matrix3d::Identity();
  g.edges.push_back(edge(0, 1, se2(1, 0, 0.5), info));
  g.edges.push_back(edge(1, 2, se2(2, 1, -0.2), info));
  g.edges.push_back(edge(3, 2, se2(0.5, 0.5, 1.0), info));  // walked backwards
  const PoseGraph out = initialize_spanning_tree(g, true);
  const Eigen::Isometry3d T1 = se2(1, 0, 0.5);
  const Eigen::Isometry3d T2 = T1 * se2(2, 1, -0.2);
  const Eigen::Isometry3d T3 = T2 * se2(0.5, 0.5, 1.0).inverse();
  EXPECT_TRUE(out.vertices[0].T_world_vertex.isApprox(Eigen::Isometry3d::Identity(), 1e-12));
  EXPECT_TRUE(out.vertices[1].T_world_vertex.isApprox(T1, 1e-12));
  EXPECT_TRUE(out.vertices[2].T_world_vertex.isApprox(T2, 1e-12));
  EXPECT_TRUE(out.vertices[3].T_world_vertex.isApprox(T3, 1e-12));
  for (const auto& v : out.vertices) EXPECT_TRUE(v.has_estimate);
}

TEST(Initialization, ChordalIsExactWithoutNoise) {
  for (bool planar : {true, false}) {
    Synthetic s = make_loop(planar, 30, 0.0, 0.0, 3u);
    PoseGraph start = s.graph;
    for (std::size_t k = 1; k < start.vertices.size(); ++k) start.vertices[k].has_estimate = false;
    // Information must be finite: replace the 1/0 of the zero-noise graph.
    for (auto& e : start.edges) e.information = Eigen::MatrixXd::Identity(planar ? 3 : 6, planar ? 3 : 6);
    const PoseGraph out = initialize_chordal(start);
    for (std::size_t k = 0; k < s.truth.size(); ++k) {
      EXPECT_LT(angle_between(out.vertices[k].T_world_vertex.linear(), s.truth[k].linear()), 1e-9) << k;
      EXPECT_LT((out.vertices[k].T_world_vertex.translation() - s.truth[k].translation()).norm(), 1e-9) << k;
    }
    EXPECT_LT(se_sync_objective(out), 1e-15);
  }
}

// ---- The 3D SE-Sync stage's closed-form Jacobians (se_sync_cost.hpp), against central differences.

Eigen::Isometry3d pose3(double x, double y, double z, const Eigen::Vector3d& rotation_vector) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(rotation_vector.norm(), rotation_vector.normalized()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

using Residual12 = Eigen::Matrix<double, 12, 1>;
using Jacobian12 = Eigen::Matrix<double, 12, 12, Eigen::RowMajor>;
using Tangent12x6 = Eigen::Matrix<double, 12, 6, Eigen::RowMajor>;

TEST(SeSyncSe3Jacobians, MatchCentralDifferences) {
  const Eigen::Isometry3d Ti = pose3(1.0, -2.0, 0.5, Eigen::Vector3d(0.3, -0.7, 1.1));
  const Eigen::Isometry3d Tj = pose3(2.5, -1.0, 0.2, Eigen::Vector3d(-0.4, 0.2, 2.0));
  const Eigen::Isometry3d Tij = pose3(1.2, 0.9, -0.4, Eigen::Vector3d(-0.6, 0.9, 0.8));
  const SeSyncWeights w{7.0, 3.0};
  const Se3Block bi = se3_block(Ti), bj = se3_block(Tj);
  Residual12 r;
  Jacobian12 Ji, Jj;
  se_sync_se3_residual(bi.data(), bj.data(), Tij, w, r.data(), Ji.data(), Jj.data());
  // |r|^2 is the edge's term of f.
  const Eigen::Matrix3d dR = Tj.linear() - Ti.linear() * Tij.linear();
  const Eigen::Vector3d dt = Tj.translation() - Ti.translation() - Ti.linear() * Tij.translation();
  EXPECT_NEAR(r.squaredNorm(), w.kappa * dR.squaredNorm() + w.tau * dt.squaredNorm(), 1e-12);

  auto residual_at = [&](const Se3Block& a, const Se3Block& b) {
    Residual12 out;
    se_sync_se3_residual(a.data(), b.data(), Tij, w, out.data(), nullptr, nullptr);
    return out;
  };
  // Ambient: the residual is linear in the block, so central differences are exact to rounding.
  const double h = 1e-6;
  for (int k = 0; k < kSe3BlockSize; ++k) {
    Se3Block plus = bi, minus = bi;
    plus(k) += h;
    minus(k) -= h;
    const Residual12 numeric_i = (residual_at(plus, bj) - residual_at(minus, bj)) / (2 * h);
    EXPECT_LT((Ji.col(k) - numeric_i).norm(), 1e-8) << "d r / d block_i(" << k << ")";
    plus = bj;
    minus = bj;
    plus(k) += h;
    minus(k) -= h;
    const Residual12 numeric_j = (residual_at(bi, plus) - residual_at(bi, minus)) / (2 * h);
    EXPECT_LT((Jj.col(k) - numeric_j).norm(), 1e-8) << "d r / d block_j(" << k << ")";
  }
  // Tangent (what the solver uses): J * PlusJacobian against differences through Plus, R Exp(w).
  Tangent12x6 Pi, Pj;
  se3_block_plus_jacobian(bi.data(), Pi.data());
  se3_block_plus_jacobian(bj.data(), Pj.data());
  const Tangent12x6 Ti_analytic = Ji * Pi, Tj_analytic = Jj * Pj;
  for (int k = 0; k < kSe3TangentSize; ++k) {
    Eigen::Matrix<double, 6, 1> delta = Eigen::Matrix<double, 6, 1>::Zero();
    Se3Block plus, minus;
    delta(k) = h;
    se3_block_plus(bi.data(), delta.data(), plus.data());
    delta(k) = -h;
    se3_block_plus(bi.data(), delta.data(), minus.data());
    const Residual12 numeric_i = (residual_at(plus, bj) - residual_at(minus, bj)) / (2 * h);
    EXPECT_LT((Ti_analytic.col(k) - numeric_i).norm(), 1e-7) << "d r / d tangent_i(" << k << ")";
    delta(k) = h;
    se3_block_plus(bj.data(), delta.data(), plus.data());
    delta(k) = -h;
    se3_block_plus(bj.data(), delta.data(), minus.data());
    const Residual12 numeric_j = (residual_at(bi, plus) - residual_at(bi, minus)) / (2 * h);
    EXPECT_LT((Tj_analytic.col(k) - numeric_j).norm(), 1e-7) << "d r / d tangent_j(" << k << ")";
  }
}

TEST(SeSyncSe3Jacobians, PlusStaysOnSe3) {
  const Eigen::Isometry3d T = pose3(1.0, 2.0, 3.0, Eigen::Vector3d(0.5, -1.5, 0.25));
  const Se3Block b = se3_block(T);
  EXPECT_TRUE(se3_from_block(b.data()).isApprox(T, 1e-12));
  const Eigen::Matrix<double, 6, 1> delta = (Eigen::Matrix<double, 6, 1>() << 0.1, -0.2, 0.3, 0.4, -0.5, 0.6).finished();
  Se3Block moved;
  se3_block_plus(b.data(), delta.data(), moved.data());
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix3d>(moved.data() + 3);
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-14);
  const Eigen::Matrix3d expected = T.linear() * pose3(0, 0, 0, delta.tail<3>()).linear();
  EXPECT_LT((R - expected).norm(), 1e-14);
  EXPECT_LT((moved.head<3>() - (T.translation() + delta.head<3>())).norm(), 1e-14);
  // A rotation far below 1e-6 rad (the series branch of Exp) moves R by that much, to first order.
  const Eigen::Matrix<double, 6, 1> tiny = (Eigen::Matrix<double, 6, 1>() << 0, 0, 0, 1e-9, 0, 0).finished();
  se3_block_plus(b.data(), tiny.data(), moved.data());
  Tangent12x6 P;
  se3_block_plus_jacobian(b.data(), P.data());
  EXPECT_LT((moved - b - P * tiny).norm(), 1e-15);  // rounding of O(1) entries; the step is 1e-9
}

// A tinyGrid3D-like graph: a 3 x 3 grid of poses on a tilted, twisted sheet, edges along the grid lines
// and both diagonals of one cell, noisy measurements.
PoseGraph small_grid_3d() {
  std::mt19937 rng(19u);
  std::normal_distribution<double> noise(0.0, 1.0);
  PoseGraph g;
  g.kind = PoseGraph::Kind::kSE3;
  std::vector<Eigen::Isometry3d> truth;
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) {
      truth.push_back(pose3(x, y, 0.2 * x * y, Eigen::Vector3d(0.1 * y, -0.2 * x, 0.3 * (x + y) + 0.01)));
      PoseGraph::Vertex v;
      v.id = 3 * y + x;
      v.T_world_vertex = truth.back();
      g.vertices.push_back(v);
    }
  }
  Eigen::Matrix<double, 6, 1> diag;
  diag << 100, 100, 100, 400, 400, 400;
  auto add = [&](int i, int j) {
    const Eigen::Vector3d w(0.05 * noise(rng), 0.05 * noise(rng), 0.05 * noise(rng));
    const Eigen::Isometry3d d = pose3(0.1 * noise(rng), 0.1 * noise(rng), 0.1 * noise(rng), w);
    const auto ui = static_cast<std::size_t>(i), uj = static_cast<std::size_t>(j);
    g.edges.push_back(edge(i, j, truth[ui].inverse() * truth[uj] * d, diag.asDiagonal().toDenseMatrix()));
  };
  for (int y = 0; y < 3; ++y) {
    for (int x = 0; x < 3; ++x) {
      if (x + 1 < 3) add(3 * y + x, 3 * y + x + 1);
      if (y + 1 < 3) add(3 * y + x, 3 * y + x + 3);
    }
  }
  add(0, 4);
  add(1, 3);
  // A start away from the truth, so that the stages have work to do.
  for (std::size_t k = 1; k < g.vertices.size(); ++k) {
    g.vertices[k].T_world_vertex = g.vertices[k].T_world_vertex * pose3(0.2, -0.1, 0.1, Eigen::Vector3d(0.1, 0.1, -0.2));
  }
  return g;
}

TEST(Optimizer, AnalyticSe3StageReachesTheAutodiffOptimum) {
  const PoseGraph g = small_grid_3d();
  for (auto init : {OptimizerOptions::Init::kAsGiven, OptimizerOptions::Init::kChordal}) {
    OptimizerOptions autodiff;
    autodiff.init = init;
    autodiff.chi2_stage = OptimizerOptions::Chi2Stage::kOff;
    autodiff.se_sync_function_tolerance = 1e-12;
    autodiff.analytic_jacobians = false;
    OptimizerOptions analytic = autodiff;
    analytic.analytic_jacobians = true;
    const OptimizationResult a = optimize(g, autodiff);
    const OptimizationResult b = optimize(g, analytic);
    EXPECT_TRUE(b.converged) << b.message;
    EXPECT_LT(b.final_se_sync, (init == OptimizerOptions::Init::kAsGiven ? 0.5 : 1.0) * b.initial_se_sync);
    EXPECT_NEAR(b.final_se_sync, a.final_se_sync, 1e-9 * a.final_se_sync);
    for (std::size_t k = 0; k < g.vertices.size(); ++k) {
      EXPECT_TRUE(b.graph.vertices[k].T_world_vertex.isApprox(a.graph.vertices[k].T_world_vertex, 1e-5)) << k;
      const Eigen::Matrix3d R = b.graph.vertices[k].T_world_vertex.linear();
      EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    }
    // The defaults (1e-6 tolerance, chi2 stage skipped from a chordal start) and the path up to
    // 2026-12-14 (chi2 stage, then 1e-12) agree on f to well within the 1e-3 the benchmarks are held to.
    OptimizerOptions defaults;
    defaults.init = init;
    OptimizerOptions before = autodiff;
    before.chi2_stage = OptimizerOptions::Chi2Stage::kOn;
    const OptimizationResult d = optimize(g, defaults);
    const OptimizationResult o = optimize(g, before);
    EXPECT_NEAR(d.final_se_sync, o.final_se_sync, 1e-5 * o.final_se_sync);
    EXPECT_EQ(d.chi2_stage_ran, init != OptimizerOptions::Init::kChordal);
    EXPECT_TRUE(o.chi2_stage_ran);
  }
}

TEST(Optimizer, Chi2StageAutoRunsUnlessSeSyncFollowsAChordalStart) {
  OptimizerOptions o;
  EXPECT_FALSE(o.runs_chi2_stage());  // defaults: chordal, then SE-Sync
  o.refine_se_sync = false;           // the keyframe graph's chi2 with Huber
  EXPECT_TRUE(o.runs_chi2_stage());
  o.refine_se_sync = true;
  o.init = OptimizerOptions::Init::kAsGiven;
  EXPECT_TRUE(o.runs_chi2_stage());
  o.chi2_stage = OptimizerOptions::Chi2Stage::kOff;
  EXPECT_FALSE(o.runs_chi2_stage());
  o.refine_se_sync = false;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->field, "chi2_stage");
  o = OptimizerOptions{};
  o.se_sync_function_tolerance = 0.0;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->field, "se_sync_function_tolerance");
}

TEST(Optimizer, RejectsEdgeToMissingVertex) {
  PoseGraph g;
  g.kind = PoseGraph::Kind::kSE2;
  g.vertices.resize(2);
  g.vertices[0].id = 0;
  g.vertices[1].id = 1;
  g.edges.push_back(edge(0, 1, se2(1, 0, 0), Eigen::Matrix3d::Identity()));
  g.edges.push_back(edge(1, 7, se2(1, 0, 0), Eigen::Matrix3d::Identity()));
  try {
    optimize(g);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("missing vertex 7"), std::string::npos) << e.what();
  }
  g.edges.pop_back();
  g.edges[0].information(2, 2) = 0.0;  // PSD but singular: not positive definite
  EXPECT_THROW(optimize(g), std::invalid_argument);
}

TEST(Optimizer, ValidateNamesField) {
  OptimizerOptions o;
  EXPECT_FALSE(o.Validate().has_value());
  o.max_iterations = 0;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->field, "max_iterations");
  o = OptimizerOptions{};
  o.huber_delta = -1;
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->field, "huber_delta");
  try {
    optimize(PoseGraph{}, o);
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("huber_delta"), std::string::npos);
  }
}

std::filesystem::path data_dir() {
  return std::filesystem::path(SEMMAP_SOURCE_DIR) / ".." / "shared" / "data" / "pose_graphs";
}

void check_published(const char* file, double published) {
  const auto path = data_dir() / file;
  if (!std::filesystem::exists(path)) GTEST_SKIP() << path.string() << " not found (shared data absent)";
  const PoseGraph g = semmap::read_g2o(path.string());
  const OptimizationResult r = optimize(g, OptimizerOptions{});
  EXPECT_NEAR(r.final_se_sync, published, 1e-3 * published) << r.message;
}

TEST(RealData, IntelReachesPublishedOptimum) { check_published("intel.g2o", 52.35); }
TEST(RealData, ManhattanReachesPublishedOptimum) { check_published("manhattan.g2o", 6432.0); }
TEST(RealData, ParkingGarageReachesPublishedOptimum) { check_published("parking-garage.g2o", 1.263); }

}  // namespace
