#pragma once
// Initial guesses for pose-graph optimisation and the input checks every entry point shares.
//
// Gauge: the "anchors" are the vertices marked fixed (FIX lines) that have an estimate; when there is
// none, the lowest-id vertex is the single anchor, kept at its estimate (identity if it has none).

#include <vector>

#include "semmap/core/g2o.hpp"

namespace semmap::pose_graph {

// Throws std::invalid_argument naming the problem for: no vertex, an edge naming a missing vertex,
// an edge from a vertex to itself, an information matrix of the wrong size / non-finite / not positive
// definite, a measurement rotation that is not orthonormal, or a vertex not connected to an anchor.
void check_pose_graph(const PoseGraph& graph);

// Indices (into graph.vertices) of the anchors, as defined above.
std::vector<int> anchor_indices(const PoseGraph& graph);

// Breadth-first spanning tree from the anchors, composing edge measurements (T_j = T_i T_ij, or
// T_i = T_j T_ij^-1 walking an edge backwards). only_missing = true: vertices with an estimate keep it
// and also seed the search; false: every non-anchor pose is replaced. All vertices get has_estimate.
PoseGraph initialize_spanning_tree(const PoseGraph& graph, bool only_missing);

// Chordal relaxation (Carlone et al., ICRA 2015): rotations from the linear least squares
//   min sum_edges kappa ||R_j - R_i R_ij||_F^2 over unconstrained d x d matrices (anchors fixed),
// solved one matrix row at a time (the rows decouple) with a sparse LDLT of the normal equations,
// each result projected to SO(d) by SVD; then translations from the linear least squares
//   min sum_edges tau ||t_j - t_i - R_i t_ij||^2 given those rotations (one coordinate at a time).
// kappa, tau are the SE-Sync weights (se_sync_cost.hpp). Ignores the estimates of non-anchor vertices.
PoseGraph initialize_chordal(const PoseGraph& graph);

}  // namespace semmap::pose_graph
