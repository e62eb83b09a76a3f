#include "semmap/fleet_align/joint_graph.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>
#include <string>

#include "semmap/fleet_align/frame_hypotheses.hpp"
#include "semmap/pose_graph/keyframe_graph.hpp"

namespace semmap::fleet_align {
namespace {

Eigen::Isometry3d flattened(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = levelled(T);
  out.translation().z() = 0.0;
  return out;
}

void check_dense(const PoseGraph& g, const char* name) {
  for (std::size_t k = 0; k < g.vertices.size(); ++k) {
    if (g.vertices[k].id != static_cast<int>(k)) {
      throw std::invalid_argument(std::string("optimize_joint: graph ") + name + " vertex " + std::to_string(k) +
                                  " has id " + std::to_string(g.vertices[k].id) + " (ids must be 0..n-1 in order)");
    }
  }
}

// Yaw and translation taking `from` onto `to` by least squares over the positions (2D Procrustes on
// x, y; z by the mean offset).
Eigen::Isometry3d level_fit(const std::vector<Eigen::Vector3d>& from, const std::vector<Eigen::Vector3d>& to) {
  Eigen::Vector3d mf = Eigen::Vector3d::Zero(), mt = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < from.size(); ++i) {
    mf += from[i];
    mt += to[i];
  }
  mf /= static_cast<double>(from.size());
  mt /= static_cast<double>(to.size());
  double s = 0.0, c = 0.0;
  for (std::size_t i = 0; i < from.size(); ++i) {
    const Eigen::Vector2d p = (from[i] - mf).head<2>(), q = (to[i] - mt).head<2>();
    c += p.dot(q);
    s += p.x() * q.y() - p.y() * q.x();
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(s, c), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = mt - T.linear() * mf;
  return T;
}

}  // namespace

PoseGraph chain_graph(const std::vector<Eigen::Isometry3d>& T_map_keyframes, PoseGraph::Kind kind,
                      double sigma_translation_m, double sigma_rotation_rad) {
  PoseGraph g;
  g.kind = kind;
  Covariance6 covariance = Covariance6::Zero();
  covariance.diagonal().head<3>().setConstant(sigma_translation_m * sigma_translation_m);
  covariance.diagonal().tail<3>().setConstant(sigma_rotation_rad * sigma_rotation_rad);
  const Eigen::MatrixXd information = pose_graph::information_from_covariance(kind, covariance);
  for (std::size_t k = 0; k < T_map_keyframes.size(); ++k) {
    PoseGraph::Vertex v;
    v.id = static_cast<int>(k);
    v.T_world_vertex = kind == PoseGraph::Kind::kSE2 ? flattened(T_map_keyframes[k]) : T_map_keyframes[k];
    v.fixed = k == 0;
    g.vertices.push_back(v);
    if (k == 0) continue;
    PoseGraph::Edge e;
    e.from = static_cast<int>(k - 1);
    e.to = static_cast<int>(k);
    e.T_from_to = g.vertices[k - 1].T_world_vertex.inverse() * v.T_world_vertex;
    e.information = information;
    g.edges.push_back(std::move(e));
  }
  return g;
}

JointResult optimize_joint(const PoseGraph& graph_a, const PoseGraph& graph_b, const std::vector<InterRobotEdge>& edges,
                           const Eigen::Isometry3d& initial_T_a_b, const pose_graph::OptimizerOptions& options) {
  const auto start = std::chrono::steady_clock::now();
  if (graph_a.kind != graph_b.kind) throw std::invalid_argument("optimize_joint: one graph is SE(2), the other SE(3)");
  if (edges.empty()) throw std::invalid_argument("optimize_joint: no inter-robot edge joins the graphs");
  check_dense(graph_a, "a");
  check_dense(graph_b, "b");
  const bool planar = graph_a.kind == PoseGraph::Kind::kSE2;
  const int offset = static_cast<int>(graph_a.vertices.size()) + 1;  // largest id of a + 2

  PoseGraph joint;
  joint.kind = graph_a.kind;
  for (PoseGraph::Vertex v : graph_a.vertices) {
    v.fixed = v.id == 0;  // a's frame is the fleet frame
    joint.vertices.push_back(v);
  }
  const Eigen::Isometry3d T_a_b = planar ? flattened(initial_T_a_b) : initial_T_a_b;
  for (PoseGraph::Vertex v : graph_b.vertices) {
    v.id += offset;
    v.fixed = false;
    v.T_world_vertex = T_a_b * v.T_world_vertex;
    v.has_estimate = true;
    joint.vertices.push_back(v);
  }
  joint.edges = graph_a.edges;
  for (PoseGraph::Edge e : graph_b.edges) {
    e.from += offset;
    e.to += offset;
    joint.edges.push_back(std::move(e));
  }
  for (const InterRobotEdge& edge : edges) {
    if (edge.keyframe_a >= graph_a.vertices.size() || edge.keyframe_b >= graph_b.vertices.size()) {
      throw std::invalid_argument("optimize_joint: an inter-robot edge names keyframe " +
                                  std::to_string(edge.keyframe_a) + " / " + std::to_string(edge.keyframe_b) +
                                  " beyond the graphs");
    }
    PoseGraph::Edge e;
    e.from = static_cast<int>(edge.keyframe_a);
    e.to = static_cast<int>(edge.keyframe_b) + offset;
    e.T_from_to = planar ? flattened(edge.T_a_b) : edge.T_a_b;
    e.information = pose_graph::information_from_covariance(joint.kind, edge.covariance);
    joint.edges.push_back(std::move(e));
  }

  const pose_graph::OptimizationResult result = pose_graph::optimize(joint, options);
  JointResult out;
  out.converged = result.converged;
  out.message = result.message;
  std::vector<Eigen::Vector3d> own, fleet;
  for (const PoseGraph::Vertex& v : result.graph.vertices) {
    if (v.id < offset) {
      out.T_a_keyframes_a.push_back(v.T_world_vertex);
    } else {
      const auto k = static_cast<std::size_t>(v.id - offset);
      out.T_a_keyframes_b.push_back(v.T_world_vertex);
      own.push_back(graph_b.vertices[k].T_world_vertex.translation());
      fleet.push_back(v.T_world_vertex.translation());
    }
  }
  // One keyframe gives T_a_b on its own; more are fitted, so b's map bending under the joint
  // optimisation does not tilt the answer towards one keyframe.
  out.T_a_b = own.size() >= 2 ? level_fit(own, fleet)
                              : levelled(out.T_a_keyframes_b.front() * graph_b.vertices.front().T_world_vertex.inverse());
  out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return out;
}

}  // namespace semmap::fleet_align
