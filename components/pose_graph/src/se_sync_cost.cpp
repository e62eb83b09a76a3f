#include "semmap/pose_graph/se_sync_cost.hpp"

#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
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

}  // namespace semmap::pose_graph
