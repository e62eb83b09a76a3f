#include "semmap/pose_graph/initialization.hpp"

#include <cmath>
#include <deque>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <Eigen/Cholesky>
#include <Eigen/SVD>
#include <Eigen/Sparse>
#include <Eigen/SparseCholesky>

#include "semmap/pose_graph/se_sync_cost.hpp"

namespace semmap::pose_graph {

namespace {

std::unordered_map<int, int> index_by_id(const PoseGraph& graph) {
  std::unordered_map<int, int> index;
  for (std::size_t k = 0; k < graph.vertices.size(); ++k) index[graph.vertices[k].id] = static_cast<int>(k);
  return index;
}

std::string edge_name(const PoseGraph::Edge& e) {
  return "edge " + std::to_string(e.from) + " -> " + std::to_string(e.to);
}

// Projection of a d x d matrix to the nearest rotation (Frobenius norm).
Eigen::MatrixXd project_to_so(const Eigen::MatrixXd& m) {
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(m, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::MatrixXd u = svd.matrixU();
  const Eigen::MatrixXd v = svd.matrixV();
  if ((u * v.transpose()).determinant() < 0) u.col(u.cols() - 1) *= -1.0;
  return u * v.transpose();
}

Eigen::Isometry3d anchor_pose(const PoseGraph::Vertex& v) {
  return v.has_estimate ? v.T_world_vertex : Eigen::Isometry3d::Identity();
}

}  // namespace

void check_pose_graph(const PoseGraph& graph) {
  if (graph.vertices.empty()) throw std::invalid_argument("pose graph: no vertex");
  const int dim = graph.kind == PoseGraph::Kind::kSE2 ? 3 : 6;
  const auto index = index_by_id(graph);
  std::vector<std::vector<int>> adjacency(graph.vertices.size());
  for (const PoseGraph::Edge& e : graph.edges) {
    const auto fi = index.find(e.from);
    const auto fj = index.find(e.to);
    if (fi == index.end() || fj == index.end()) {
      throw std::invalid_argument("pose graph: " + edge_name(e) + " names missing vertex " +
                                  std::to_string(fi == index.end() ? e.from : e.to));
    }
    if (e.from == e.to) throw std::invalid_argument("pose graph: " + edge_name(e) + " joins a vertex to itself");
    if (e.information.rows() != dim || e.information.cols() != dim) {
      throw std::invalid_argument("pose graph: " + edge_name(e) + " needs a " + std::to_string(dim) + "x" +
                                  std::to_string(dim) + " information matrix");
    }
    if (!e.information.allFinite()) {
      throw std::invalid_argument("pose graph: " + edge_name(e) + " has a non-finite information matrix");
    }
    Eigen::LLT<Eigen::MatrixXd> llt(e.information);
    if (llt.info() != Eigen::Success) {
      throw std::invalid_argument("pose graph: " + edge_name(e) + " has an information matrix that is not positive definite");
    }
    const Eigen::Matrix3d r = e.T_from_to.linear();
    if (!e.T_from_to.matrix().allFinite() || (r.transpose() * r - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        r.determinant() < 0) {
      throw std::invalid_argument("pose graph: " + edge_name(e) + " has a measurement that is not a rigid motion");
    }
    adjacency[static_cast<std::size_t>(fi->second)].push_back(fj->second);
    adjacency[static_cast<std::size_t>(fj->second)].push_back(fi->second);
  }
  std::vector<char> seen(graph.vertices.size(), 0);
  std::deque<int> queue;
  for (int a : anchor_indices(graph)) {
    seen[static_cast<std::size_t>(a)] = 1;
    queue.push_back(a);
  }
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    for (int n : adjacency[static_cast<std::size_t>(k)]) {
      if (!seen[static_cast<std::size_t>(n)]) {
        seen[static_cast<std::size_t>(n)] = 1;
        queue.push_back(n);
      }
    }
  }
  for (std::size_t k = 0; k < seen.size(); ++k) {
    if (!seen[k]) {
      throw std::invalid_argument("pose graph: vertex " + std::to_string(graph.vertices[k].id) +
                                  " is not connected to the anchor (fixed or lowest-id) vertex");
    }
  }
}

std::vector<int> anchor_indices(const PoseGraph& graph) {
  std::vector<int> anchors;
  for (std::size_t k = 0; k < graph.vertices.size(); ++k) {
    if (graph.vertices[k].fixed && graph.vertices[k].has_estimate) anchors.push_back(static_cast<int>(k));
  }
  if (anchors.empty() && !graph.vertices.empty()) anchors.push_back(0);
  return anchors;
}

PoseGraph initialize_spanning_tree(const PoseGraph& graph, bool only_missing) {
  check_pose_graph(graph);
  PoseGraph out = graph;
  const auto index = index_by_id(graph);
  // Incident edges per vertex.
  std::vector<std::vector<int>> incident(graph.vertices.size());
  for (std::size_t k = 0; k < graph.edges.size(); ++k) {
    incident[static_cast<std::size_t>(index.at(graph.edges[k].from))].push_back(static_cast<int>(k));
    incident[static_cast<std::size_t>(index.at(graph.edges[k].to))].push_back(static_cast<int>(k));
  }
  std::vector<char> known(graph.vertices.size(), 0);
  std::deque<int> queue;
  for (int a : anchor_indices(graph)) {
    const auto ua = static_cast<std::size_t>(a);
    out.vertices[ua].T_world_vertex = anchor_pose(graph.vertices[ua]);
    known[ua] = 1;
    queue.push_back(a);
  }
  if (only_missing) {
    for (std::size_t k = 0; k < graph.vertices.size(); ++k) {
      if (graph.vertices[k].has_estimate && !known[k]) {
        known[k] = 1;
        queue.push_back(static_cast<int>(k));
      }
    }
  }
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    const Eigen::Isometry3d T_k = out.vertices[static_cast<std::size_t>(k)].T_world_vertex;
    for (int ei : incident[static_cast<std::size_t>(k)]) {
      const PoseGraph::Edge& e = graph.edges[static_cast<std::size_t>(ei)];
      const int i = index.at(e.from);
      const int j = index.at(e.to);
      const int other = (i == k) ? j : i;
      const auto uo = static_cast<std::size_t>(other);
      if (known[uo]) continue;
      Eigen::Isometry3d T = (i == k) ? T_k * e.T_from_to : T_k * e.T_from_to.inverse();
      T.linear() = project_to_so(T.linear());
      out.vertices[uo].T_world_vertex = T;
      known[uo] = 1;
      queue.push_back(other);
    }
  }
  for (PoseGraph::Vertex& v : out.vertices) v.has_estimate = true;
  return out;
}

PoseGraph initialize_chordal(const PoseGraph& graph) {
  check_pose_graph(graph);
  const int d = graph.kind == PoseGraph::Kind::kSE2 ? 2 : 3;
  const int n = static_cast<int>(graph.vertices.size());
  const auto index = index_by_id(graph);
  const std::vector<int> anchors = anchor_indices(graph);

  // Unknown slot of each vertex (-1 for an anchor).
  std::vector<int> slot(static_cast<std::size_t>(n), 0);
  for (int a : anchors) slot[static_cast<std::size_t>(a)] = -1;
  int unknowns = 0;
  for (int k = 0; k < n; ++k) {
    if (slot[static_cast<std::size_t>(k)] == 0) slot[static_cast<std::size_t>(k)] = unknowns++;
  }
  PoseGraph out = graph;
  for (int a : anchors) out.vertices[static_cast<std::size_t>(a)].T_world_vertex = anchor_pose(graph.vertices[static_cast<std::size_t>(a)]);
  for (PoseGraph::Vertex& v : out.vertices) v.has_estimate = true;
  if (unknowns == 0) return out;

  std::vector<SeSyncWeights> weights;
  weights.reserve(graph.edges.size());
  for (const PoseGraph::Edge& e : graph.edges) weights.push_back(se_sync_weights(graph.kind, e.information));

  auto rotation_of = [&](int k) -> Eigen::MatrixXd {
    return out.vertices[static_cast<std::size_t>(k)].T_world_vertex.linear().topLeftCorner(d, d);
  };

  // --- Rotations. Row r of R_j equals row r of R_i times R_ij, i.e. x_j = M x_i with x = row^T and
  // M = R_ij^T; all d rows share the normal matrix, so they are d right-hand sides.
  {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns * d, d);
    for (std::size_t ei = 0; ei < graph.edges.size(); ++ei) {
      const PoseGraph::Edge& e = graph.edges[ei];
      const double w = weights[ei].kappa;
      const int i = index.at(e.from);
      const int j = index.at(e.to);
      const int si = slot[static_cast<std::size_t>(i)];
      const int sj = slot[static_cast<std::size_t>(j)];
      const Eigen::MatrixXd M = e.T_from_to.linear().topLeftCorner(d, d).transpose();
      const Eigen::MatrixXd MtM = M.transpose() * M;
      for (int a = 0; a < d; ++a) {
        for (int b = 0; b < d; ++b) {
          if (sj >= 0 && a == b) triplets.emplace_back(sj * d + a, sj * d + b, w);
          if (si >= 0) triplets.emplace_back(si * d + a, si * d + b, w * MtM(a, b));
          if (si >= 0 && sj >= 0) {
            triplets.emplace_back(si * d + a, sj * d + b, -w * M(b, a));  // -w M^T
            triplets.emplace_back(sj * d + a, si * d + b, -w * M(a, b));  // -w M
          }
        }
      }
      if (si < 0 && sj >= 0) {  // x_j - M x_i(known)
        const Eigen::MatrixXd xi = rotation_of(i).transpose();  // column r = row r of R_i
        rhs.middleRows(sj * d, d) += w * M * xi;
      } else if (sj < 0 && si >= 0) {  // x_j(known) - M x_i
        const Eigen::MatrixXd xj = rotation_of(j).transpose();
        rhs.middleRows(si * d, d) += w * M.transpose() * xj;
      }
    }
    Eigen::SparseMatrix<double> H(unknowns * d, unknowns * d);
    H.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
    if (solver.info() != Eigen::Success) throw std::runtime_error("initialize_chordal: rotation system is singular");
    const Eigen::MatrixXd x = solver.solve(rhs);
    for (int k = 0; k < n; ++k) {
      const int s = slot[static_cast<std::size_t>(k)];
      if (s < 0) continue;
      const Eigen::MatrixXd r = project_to_so(x.middleRows(s * d, d).transpose());
      Eigen::Matrix3d r3 = Eigen::Matrix3d::Identity();
      r3.topLeftCorner(d, d) = r;
      out.vertices[static_cast<std::size_t>(k)].T_world_vertex.linear() = r3;
    }
  }

  // --- Translations: t_j - t_i = R_i t_ij, a scalar weighted Laplacian per coordinate.
  {
    std::vector<Eigen::Triplet<double>> triplets;
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(unknowns, d);
    for (std::size_t ei = 0; ei < graph.edges.size(); ++ei) {
      const PoseGraph::Edge& e = graph.edges[ei];
      const double w = weights[ei].tau;
      const int i = index.at(e.from);
      const int j = index.at(e.to);
      const int si = slot[static_cast<std::size_t>(i)];
      const int sj = slot[static_cast<std::size_t>(j)];
      const Eigen::VectorXd m = rotation_of(i) * e.T_from_to.translation().head(d);
      const Eigen::VectorXd ti = out.vertices[static_cast<std::size_t>(i)].T_world_vertex.translation().head(d);
      const Eigen::VectorXd tj = out.vertices[static_cast<std::size_t>(j)].T_world_vertex.translation().head(d);
      if (si >= 0 && sj >= 0) {
        triplets.emplace_back(si, si, w);
        triplets.emplace_back(sj, sj, w);
        triplets.emplace_back(si, sj, -w);
        triplets.emplace_back(sj, si, -w);
        rhs.row(sj) += w * m.transpose();
        rhs.row(si) -= w * m.transpose();
      } else if (sj >= 0) {
        triplets.emplace_back(sj, sj, w);
        rhs.row(sj) += w * (ti + m).transpose();
      } else if (si >= 0) {
        triplets.emplace_back(si, si, w);
        rhs.row(si) += w * (tj - m).transpose();
      }
    }
    Eigen::SparseMatrix<double> H(unknowns, unknowns);
    H.setFromTriplets(triplets.begin(), triplets.end());
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> solver(H);
    if (solver.info() != Eigen::Success) throw std::runtime_error("initialize_chordal: translation system is singular");
    const Eigen::MatrixXd x = solver.solve(rhs);
    for (int k = 0; k < n; ++k) {
      const int s = slot[static_cast<std::size_t>(k)];
      if (s < 0) continue;
      Eigen::Vector3d t = Eigen::Vector3d::Zero();
      t.head(d) = x.row(s).transpose();
      out.vertices[static_cast<std::size_t>(k)].T_world_vertex.translation() = t;
    }
  }
  return out;
}

}  // namespace semmap::pose_graph
