#pragma once
// Pose-graph optimisation with Ceres (Levenberg-Marquardt, sparse normal Cholesky, one thread).
//
// Two stages, both from the chosen initial guess:
//  1. g2o's chi2: sum_edges e^T I e with e = t2v(T_ij^-1 T_i^-1 T_j) as g2o defines it
//     (2D: delta translation and normalised delta angle; 3D: delta translation and the vector part of
//     the delta quaternion, matching the 6x6 information's (x,y,z,qx,qy,qz) order), each residual
//     whitened by the Cholesky factor of I. Optional Huber loss on loop closures (edges whose ids are
//     not consecutive); odometry edges (|to - from| == 1) stay quadratic.
//  2. (refine_se_sync) the SE-Sync objective itself (se_sync_cost.hpp), whose published optima the
//     benchmarks report: residuals sqrt(kappa)(R_j - R_i R_ij) and sqrt(tau)(t_j - t_i - R_i t_ij).
//     The chi2 minimiser weighs rotations and translations differently, so its f is slightly above
//     the SE-Sync minimum; this stage closes that gap. Not robustified.
// By default (Chi2Stage::kAuto) stage 1 is skipped when stage 2 follows a chordal start: the chordal
// guess minimises a relaxation of the SE-Sync objective, so stage 1 only walks away from it (sphere2500:
// f 1971 at the chordal guess, 2130 after stage 1, 1687 at the optimum either way) and costs time.
// Gauge: the anchors of initialization.hpp (FIX vertices, else the lowest-id vertex) are held constant.
#include <optional>
#include <string>

#include "semmap/core/g2o.hpp"
#include "semmap/core/options.hpp"

namespace semmap::pose_graph {

struct OptimizerOptions {
  enum class Init {
    kAsGiven,       // the graph's estimates; vertices without one get the spanning-tree guess
    kSpanningTree,  // every pose from the breadth-first composition of measurements
    kChordal        // chordal-relaxation rotations, then linear translations
  };
  Init init = Init::kChordal;
  enum class Chi2Stage {
    kAuto,  // run stage 1 unless stage 2 follows a chordal start
    kOn,    // always run stage 1 (the behaviour up to 2026-12-14)
    kOff    // stage 2 straight from the initial guess
  };
  int max_iterations = 100;          // per stage
  double function_tolerance = 1e-12; // stage 1: Ceres' relative cost-change tolerance
  // Stage 2 stops when a step lowers f by less than this fraction of f. Its Gauss-Newton steps
  // converge linearly near the optimum (sphere2500: each step gains ~0.7 of the previous), so the f
  // left to gain is at most ~2.5x the last change: 1e-6 stops within ~3e-6 of the optimum, far inside
  // the 1e-3 the benchmarks are held to, where 1e-12 spent 40 more iterations on the last 2e-6.
  double se_sync_function_tolerance = 1e-6;
  bool robust_loss = false;          // Huber on loop closures in stage 1
  double huber_delta = 1.0;          // in whitened residual units (sigma)
  Chi2Stage chi2_stage = Chi2Stage::kAuto;
  bool refine_se_sync = true;        // run stage 2
  // Stage 2 on SE(3): closed-form Jacobians on one 12-number block per pose [t, R] with an SO(3)
  // manifold (R Exp(w)), and LM steps stretched along their direction once the Gauss-Newton model is
  // seen to be too steep (pose_graph_optimizer.cpp). false: Ceres' autodiff on (t, quaternion) blocks,
  // plain LM, the path up to 2026-12-14 (kept so pose_graph_bench can time both in one run).
  // 2D always takes the autodiff path (already fast).
  bool analytic_jacobians = true;
  std::optional<OptionError> Validate() const {
    if (auto e = require_positive("max_iterations", max_iterations)) return e;
    if (auto e = require_positive("function_tolerance", function_tolerance)) return e;
    if (auto e = require_positive("se_sync_function_tolerance", se_sync_function_tolerance)) return e;
    if (auto e = require_positive("huber_delta", huber_delta)) return e;
    if (chi2_stage == Chi2Stage::kOff && !refine_se_sync) {
      return OptionError{"chi2_stage", "must not be kOff when refine_se_sync is false (no stage would run)"};
    }
    return std::nullopt;
  }
  // Whether stage 1 runs with these options (kAuto resolved).
  bool runs_chi2_stage() const {
    if (chi2_stage == Chi2Stage::kAuto) return !(refine_se_sync && init == Init::kChordal);
    return chi2_stage == Chi2Stage::kOn || !refine_se_sync;
  }
};

struct OptimizationResult {
  PoseGraph graph;            // the input with optimised poses, every has_estimate true
  bool converged = false;     // Ceres reported CONVERGENCE in the last stage run
  int iterations = 0;         // over both stages (Ceres iterations; LM steps on the analytic SE(3) path)
  bool chi2_stage_ran = false;
  double initial_cost = 0.0;  // stage-1 Ceres cost (1/2 chi2, robustified if asked) at the initial guess;
  double final_cost = 0.0;    // the same at the end of stage 1 (both 0 when stage 1 is off)
  double initial_se_sync = 0.0;  // SE-Sync f at the initial guess
  double stage1_se_sync = 0.0;   // SE-Sync f at the end of stage 1 (the chi2 minimiser), or initial
  double final_se_sync = 0.0;    // SE-Sync f at the returned poses
  double init_time_ms = 0.0;     // initial guess
  double time_ms = 0.0;          // both Ceres stages
  double chi2_time_ms = 0.0;     // of which stage 1
  std::string message;           // Ceres' summary of the last stage
};

// Throws std::invalid_argument for invalid options (naming the field) or a graph that
// check_pose_graph rejects (missing vertex, bad information matrix, disconnected vertex, ...).
OptimizationResult optimize(const PoseGraph& graph, const OptimizerOptions& options = {});

}  // namespace semmap::pose_graph
