#pragma once
// The SE-Sync objective (Rosen et al., IJRR 2019), the quantity the published optima of the
// pose-graph benchmarks refer to (see /work/shared/data/README.md, "pose_graphs"):
//   f = sum_edges kappa * ||R_j - R_i R_ij||_F^2 + tau * ||t_j - t_i - R_i t_ij||^2   (no 1/2)
// with weights from each edge's information matrix I:
//   2D: tau = 2 / tr((I_tt)^-1), kappa = I_thetatheta       (R is 2x2, t is 2D)
//   3D: tau = 3 / tr((I_tt)^-1), kappa = 3 / (2 tr((I_RR)^-1))   (I_tt, I_RR the 3x3 diagonal blocks)

#include "semmap/core/g2o.hpp"

namespace semmap::pose_graph {

struct SeSyncWeights {
  double kappa = 0.0;  // rotation weight
  double tau = 0.0;    // translation weight
};

// The weights of one edge of a graph of the given kind. Throws std::invalid_argument when the
// information matrix has the wrong size or a block to invert is singular.
SeSyncWeights se_sync_weights(PoseGraph::Kind kind, const Eigen::MatrixXd& information);

// f evaluated at the graph's vertex poses (T_world_vertex, whether or not has_estimate is set).
// Throws std::invalid_argument for an edge that names a missing vertex or has a bad information matrix.
double se_sync_objective(const PoseGraph& graph);

}  // namespace semmap::pose_graph
