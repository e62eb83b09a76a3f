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
  int max_iterations = 100;          // per stage
  double function_tolerance = 1e-12; // Ceres' relative cost-change tolerance
  bool robust_loss = false;          // Huber on loop closures in stage 1
  double huber_delta = 1.0;          // in whitened residual units (sigma)
  bool chi2_stage = true;            // run stage 1 (false: stage 2 straight from the initial guess)
  bool refine_se_sync = true;        // run stage 2
  std::optional<OptionError> Validate() const {
    if (auto e = require_positive("max_iterations", max_iterations)) return e;
    if (auto e = require_positive("function_tolerance", function_tolerance)) return e;
    if (auto e = require_positive("huber_delta", huber_delta)) return e;
    if (!chi2_stage && !refine_se_sync) return OptionError{"chi2_stage", "or refine_se_sync must be true (both false)"};
    return std::nullopt;
  }
};

struct OptimizationResult {
  PoseGraph graph;            // the input with optimised poses, every has_estimate true
  bool converged = false;     // Ceres reported CONVERGENCE in the last stage run
  int iterations = 0;         // over both stages
  double initial_cost = 0.0;  // stage-1 Ceres cost (1/2 chi2, robustified if asked) at the initial guess;
  double final_cost = 0.0;    // the same at the end of stage 1 (both 0 when stage 1 is off)
  double initial_se_sync = 0.0;  // SE-Sync f at the initial guess
  double stage1_se_sync = 0.0;   // SE-Sync f at the end of stage 1 (the chi2 minimiser), or initial
  double final_se_sync = 0.0;    // SE-Sync f at the returned poses
  double init_time_ms = 0.0;     // initial guess
  double time_ms = 0.0;          // both Ceres stages
  std::string message;           // Ceres' summary of the last stage
};

// Throws std::invalid_argument for invalid options (naming the field) or a graph that
// check_pose_graph rejects (missing vertex, bad information matrix, disconnected vertex, ...).
OptimizationResult optimize(const PoseGraph& graph, const OptimizerOptions& options = {});

}  // namespace semmap::pose_graph
