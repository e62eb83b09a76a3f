#pragma once
// The SE-Sync objective (Rosen et al., IJRR 2019), the quantity the published optima of the
// pose-graph benchmarks refer to (see /work/shared/data/README.md, "pose_graphs"):
//   f = sum_edges kappa * ||R_j - R_i R_ij||_F^2 + tau * ||t_j - t_i - R_i t_ij||^2   (no 1/2)
// with weights from each edge's information matrix I:
//   2D: tau = 2 / tr((I_tt)^-1), kappa = I_thetatheta       (R is 2x2, t is 2D)
//   3D: tau = 3 / tr((I_tt)^-1), kappa = 3 / (2 tr((I_RR)^-1))   (I_tt, I_RR the 3x3 diagonal blocks)

#include <Eigen/Core>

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

// ---- The 3D SE-Sync stage with closed-form Jacobians (the optimiser's analytic path; Ceres-free so
// the tests can check it). A pose is one block of 12 numbers: [t (3), R column-major (9)], updated on
// the right: Plus([t, R], [dt, dw]) = [t + dt, R Exp(dw)]. The residual is linear in [t, R], so its
// Jacobian w.r.t. the block is constant in the poses; times Plus' Jacobian it is the tangent one.
constexpr int kSe3BlockSize = 12;
constexpr int kSe3TangentSize = 6;
using Se3Block = Eigen::Matrix<double, kSe3BlockSize, 1>;

Se3Block se3_block(const Eigen::Isometry3d& T_world_vertex);
// The block as a pose (R re-orthonormalised: the rounding of many Plus steps is not carried over).
Eigen::Isometry3d se3_from_block(const double* block);
void se3_block_plus(const double* block, const double* delta, double* block_plus);
// d Plus(block, delta) / d delta at delta = 0, 12 x 6 row-major.
void se3_block_plus_jacobian(const double* block, double* jacobian);

// Residual of one edge, sqrt(kappa) vec(R_j - R_i R_ij) (column-major) then sqrt(tau)(t_j - t_i - R_i t_ij)
// (so |r|^2 is the edge's term of f), and, when the pointers are not null, its 12 x 12 row-major
// Jacobians w.r.t. the blocks of vertex i and j.
void se_sync_se3_residual(const double* block_i, const double* block_j, const Eigen::Isometry3d& T_i_j, SeSyncWeights w,
                          double* residual, double* jacobian_i, double* jacobian_j);

}  // namespace semmap::pose_graph
