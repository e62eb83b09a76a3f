#include "semmap/pose_graph/se_sync_cost.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Geometry>
#include <Eigen/LU>

namespace semmap::pose_graph {

namespace {

double inverse_trace(const Eigen::MatrixXd& block) {
  Eigen::LLT<Eigen::MatrixXd> llt(block);
  if (llt.info() != Eigen::Success) {
    throw std::invalid_argument("se_sync_weights: information block is not positive definite");
  }
  const Eigen::MatrixXd inverse = llt.solve(Eigen::MatrixXd::Identity(block.rows(), block.cols()));
  return inverse.trace();
}

Eigen::Matrix3d hat(const Eigen::Vector3d& w) {
  Eigen::Matrix3d W;
  W << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return W;
}

// Rodrigues; below 1e-6 rad the series (sin and 1 - cos lose their digits there).
Eigen::Matrix3d so3_exp(const Eigen::Vector3d& w) {
  const double theta2 = w.squaredNorm();
  double a = 1.0 - theta2 / 6.0;  // sin(theta) / theta
  double b = 0.5 - theta2 / 24.0; // (1 - cos(theta)) / theta^2
  if (theta2 > 1e-12) {
    const double theta = std::sqrt(theta2);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta2;
  }
  const Eigen::Matrix3d W = hat(w);
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

}  // namespace

SeSyncWeights se_sync_weights(PoseGraph::Kind kind, const Eigen::MatrixXd& information) {
  SeSyncWeights w;
  if (kind == PoseGraph::Kind::kSE2) {
    if (information.rows() != 3 || information.cols() != 3) {
      throw std::invalid_argument("se_sync_weights: a 2D edge needs a 3x3 information matrix (got " +
                                  std::to_string(information.rows()) + "x" + std::to_string(information.cols()) + ")");
    }
    w.tau = 2.0 / inverse_trace(information.topLeftCorner(2, 2));
    w.kappa = information(2, 2);
  } else {
    if (information.rows() != 6 || information.cols() != 6) {
      throw std::invalid_argument("se_sync_weights: a 3D edge needs a 6x6 information matrix (got " +
                                  std::to_string(information.rows()) + "x" + std::to_string(information.cols()) + ")");
    }
    w.tau = 3.0 / inverse_trace(information.topLeftCorner(3, 3));
    w.kappa = 3.0 / (2.0 * inverse_trace(information.bottomRightCorner(3, 3)));
  }
  return w;
}

double se_sync_objective(const PoseGraph& graph) {
  const int d = graph.kind == PoseGraph::Kind::kSE2 ? 2 : 3;
  double f = 0.0;
  for (const PoseGraph::Edge& e : graph.edges) {
    const PoseGraph::Vertex* vi = graph.find(e.from);
    const PoseGraph::Vertex* vj = graph.find(e.to);
    if (vi == nullptr || vj == nullptr) {
      throw std::invalid_argument("se_sync_objective: edge " + std::to_string(e.from) + " -> " + std::to_string(e.to) +
                                  " names a missing vertex");
    }
    const SeSyncWeights w = se_sync_weights(graph.kind, e.information);
    const Eigen::MatrixXd Ri = vi->T_world_vertex.linear().topLeftCorner(d, d);
    const Eigen::MatrixXd Rj = vj->T_world_vertex.linear().topLeftCorner(d, d);
    const Eigen::MatrixXd Rij = e.T_from_to.linear().topLeftCorner(d, d);
    const Eigen::VectorXd ti = vi->T_world_vertex.translation().head(d);
    const Eigen::VectorXd tj = vj->T_world_vertex.translation().head(d);
    const Eigen::VectorXd tij = e.T_from_to.translation().head(d);
    f += w.kappa * (Rj - Ri * Rij).squaredNorm() + w.tau * (tj - ti - Ri * tij).squaredNorm();
  }
  return f;
}


Se3Block se3_block(const Eigen::Isometry3d& T_world_vertex) {
  Se3Block b;
  b.head<3>() = T_world_vertex.translation();
  const Eigen::Matrix3d R = Eigen::Quaterniond(T_world_vertex.linear()).normalized().toRotationMatrix();
  Eigen::Map<Eigen::Matrix3d> b_rotation(b.data() + 3);
  b_rotation = R;  // column-major, as Eigen stores it
  return b;
}

Eigen::Isometry3d se3_from_block(const double* block) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Map<const Eigen::Vector3d>(block);
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix3d>(block + 3);
  T.linear() = Eigen::Quaterniond(R).normalized().toRotationMatrix();
  return T;
}

void se3_block_plus(const double* block, const double* delta, double* block_plus) {
  for (int k = 0; k < 3; ++k) block_plus[k] = block[k] + delta[k];
  const Eigen::Map<const Eigen::Matrix3d> R(block + 3);
  Eigen::Map<Eigen::Matrix3d> R_plus(block_plus + 3);
  R_plus = R * so3_exp(Eigen::Map<const Eigen::Vector3d>(delta + 3));
}

void se3_block_plus_jacobian(const double* block, double* jacobian) {
  Eigen::Map<Eigen::Matrix<double, kSe3BlockSize, kSe3TangentSize, Eigen::RowMajor>> J(jacobian);
  J.setZero();
  J.topLeftCorner<3, 3>().setIdentity();
  const Eigen::Map<const Eigen::Matrix3d> R(block + 3);
  for (int k = 0; k < 3; ++k) {
    const Eigen::Matrix3d dR = R * hat(Eigen::Vector3d::Unit(k));  // d(R Exp(w)) / dw_k at w = 0
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) J(3 + 3 * c + r, 3 + k) = dR(r, c);
    }
  }
}

void se_sync_se3_residual(const double* block_i, const double* block_j, const Eigen::Isometry3d& T_i_j, SeSyncWeights w,
                          double* residual, double* jacobian_i, double* jacobian_j) {
  const double sk = std::sqrt(w.kappa), st = std::sqrt(w.tau);
  const Eigen::Map<const Eigen::Vector3d> ti(block_i), tj(block_j);
  const Eigen::Map<const Eigen::Matrix3d> Ri(block_i + 3), Rj(block_j + 3);
  const Eigen::Matrix3d Rij = T_i_j.linear();
  const Eigen::Vector3d tij = T_i_j.translation();
  Eigen::Map<Eigen::Matrix3d> r_rotation(residual);
  Eigen::Map<Eigen::Vector3d> r_translation(residual + 9);
  r_rotation = sk * (Rj - Ri * Rij);
  r_translation = st * (tj - ti - Ri * tij);
  // Row 3c + r of the rotation residual is sk (R_j(r,c) - sum_k R_i(r,k) R_ij(k,c)); R(r,c) is entry 3 + 3c + r
  // of a block. Row 9 + r is st (t_j(r) - t_i(r) - sum_k R_i(r,k) t_ij(k)).
  constexpr int n = kSe3BlockSize;
  if (jacobian_i != nullptr) {
    std::fill(jacobian_i, jacobian_i + n * n, 0.0);
    for (int c = 0; c < 3; ++c) {
      for (int r = 0; r < 3; ++r) {
        for (int k = 0; k < 3; ++k) jacobian_i[(3 * c + r) * n + 3 + 3 * k + r] = -sk * Rij(k, c);
      }
    }
    for (int r = 0; r < 3; ++r) {
      jacobian_i[(9 + r) * n + r] = -st;
      for (int k = 0; k < 3; ++k) jacobian_i[(9 + r) * n + 3 + 3 * k + r] = -st * tij(k);
    }
  }
  if (jacobian_j != nullptr) {
    std::fill(jacobian_j, jacobian_j + n * n, 0.0);
    for (int e = 0; e < 9; ++e) jacobian_j[e * n + 3 + e] = sk;
    for (int r = 0; r < 3; ++r) jacobian_j[(9 + r) * n + r] = st;
  }
}

}  // namespace semmap::pose_graph
