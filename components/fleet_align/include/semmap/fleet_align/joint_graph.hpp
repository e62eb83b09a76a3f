#pragma once
// Two robots' pose graphs and the inter-robot edges between them in one Ceres problem (the
// pose_graph component's optimiser), robot a's frame held fixed: gives every keyframe of both in
// a's frame and, from b's keyframes, T_a_b.
//
// Vertex ids: a's vertex k keeps id k; b's vertex k gets id offset + k with offset = a's largest id
// + 2. The optimiser puts its Huber loss on every edge whose ids are not consecutive: both robots'
// own loop closures (as in their own graphs) and every inter-robot edge, never an odometry edge.

#include <cstddef>
#include <string>
#include <vector>

#include "semmap/core/g2o.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/pose_graph/pose_graph_optimizer.hpp"

namespace semmap::fleet_align {

struct InterRobotEdge {
  std::size_t keyframe_a = 0;  // vertex index in graph a
  std::size_t keyframe_b = 0;  // vertex index in graph b
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // T_Ai_Bj, the registration
  Covariance6 covariance = Covariance6::Identity();          // tangent, right perturbation
};

struct JointResult {
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // level fit of b's own poses to its optimised ones
  std::vector<Eigen::Isometry3d> T_a_keyframes_a;           // a's keyframes, a's frame
  std::vector<Eigen::Isometry3d> T_a_keyframes_b;           // b's keyframes, a's frame
  bool converged = false;
  double time_ms = 0.0;
  std::string message;
};

// A chain of odometry edges between consecutive poses (for a robot whose own graph is not known),
// with the given standard deviations per edge. Vertex k is poses[k]; vertex 0 is fixed.
PoseGraph chain_graph(const std::vector<Eigen::Isometry3d>& T_map_keyframes, PoseGraph::Kind kind,
                      double sigma_translation_m, double sigma_rotation_rad);

// Vertex k of each graph must be that robot's k-th keyframe (ids 0..n-1 in order, as
// KeyframeGraph::to_pose_graph writes them). b's initial poses are initial_T_a_b times its own.
// Throws std::invalid_argument for graphs of different kinds, ids that are not 0..n-1, an edge
// naming a missing keyframe, or no inter-robot edge.
JointResult optimize_joint(const PoseGraph& graph_a, const PoseGraph& graph_b, const std::vector<InterRobotEdge>& edges,
                           const Eigen::Isometry3d& initial_T_a_b, const pose_graph::OptimizerOptions& options);

}  // namespace semmap::fleet_align
