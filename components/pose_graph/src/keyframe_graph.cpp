#include "semmap/pose_graph/keyframe_graph.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>
#include <unordered_set>

#include "semmap/core/cloud_filters.hpp"

namespace semmap::pose_graph {
namespace {

std::uint64_t voxel_key(const Eigen::Vector3f& p, double voxel_m) {
  const auto index = [&](float v) { return static_cast<std::uint64_t>(static_cast<std::int64_t>(std::floor(v / voxel_m)) + (1 << 20)) & 0x1FFFFF; };
  return index(p.x()) | index(p.y()) << 21 | index(p.z()) << 42;
}

double elapsed_ms(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

// Planar graphs keep poses exactly in the plane (write_g2o and the SE(2) optimiser require it).
Eigen::Isometry3d flattened(const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d R = T.linear();
  const double yaw = std::atan2(R(1, 0), R(0, 0));
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = Eigen::Vector3d(T.translation().x(), T.translation().y(), 0.0);
  return out;
}

}  // namespace

Covariance6 floored_covariance(Covariance6 covariance, double sigma_translation_m, double sigma_rotation_rad) {
  if (!covariance.allFinite()) covariance = Covariance6::Zero();
  covariance.diagonal().head<3>().array() += sigma_translation_m * sigma_translation_m;
  covariance.diagonal().tail<3>().array() += sigma_rotation_rad * sigma_rotation_rad;
  return 0.5 * (covariance + covariance.transpose());
}

double overlap_fraction(const PointCloud& source, const PointCloud& target, const Eigen::Isometry3d& T_target_source,
                        double voxel_m) {
  std::unordered_set<std::uint64_t> occupied;
  occupied.reserve(target.size());
  for (const auto& p : target.points) occupied.insert(voxel_key(p, voxel_m));
  const PointCloud reduced = voxel_filter(source, voxel_m);
  if (reduced.empty()) return 0.0;
  const Eigen::Isometry3f T = T_target_source.cast<float>();
  std::size_t hits = 0;
  for (const auto& p : reduced.points) hits += occupied.count(voxel_key(T * p, voxel_m));
  return static_cast<double>(hits) / static_cast<double>(reduced.size());
}

std::optional<OptionError> LoopClosureOptions::Validate() const {
  if (auto e = registration.Validate()) {
    e->field = "registration." + e->field;
    return e;
  }
  if (auto e = require_positive("search_radius_m", search_radius_m)) return e;
  if (auto e = require_in_range("min_keyframe_separation", min_keyframe_separation, 2, 1000000)) return e;
  if (auto e = require_in_range("max_candidates", max_candidates, 1, 100)) return e;
  if (auto e = require_in_range("min_overlap", min_overlap, 0.0, 1.0)) return e;
  if (auto e = require_positive("overlap_voxel_m", overlap_voxel_m)) return e;
  if (auto e = require_positive("max_correction_m", max_correction_m)) return e;
  if (auto e = require_in_range("max_correction_rad", max_correction_rad, 1e-6, M_PI)) return e;
  if (auto e = require_positive("sigma_min_translation_m", sigma_min_translation_m)) return e;
  if (auto e = require_positive("sigma_min_rotation_rad", sigma_min_rotation_rad)) return e;
  return std::nullopt;
}

std::optional<OptionError> KeyframeGraphOptions::Validate() const {
  if (auto e = loop_closure.Validate()) {
    e->field = "loop_closure." + e->field;
    return e;
  }
  if (auto e = optimizer.Validate()) {
    e->field = "optimizer." + e->field;
    return e;
  }
  return std::nullopt;
}

Eigen::MatrixXd information_from_covariance(PoseGraph::Kind kind, const Covariance6& covariance) {
  if (kind == PoseGraph::Kind::kSE2) {
    const int axes[3] = {0, 1, 5};
    Eigen::Matrix3d c;
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) c(i, j) = covariance(axes[i], axes[j]);
    Eigen::Matrix3d info = c.inverse();
    return 0.5 * (info + info.transpose());
  }
  Eigen::Matrix<double, 6, 6> D = Eigen::Matrix<double, 6, 6>::Identity();
  D.diagonal().tail<3>().setConstant(2.0);  // theta = 2 q_v
  Eigen::Matrix<double, 6, 6> info = D * covariance.inverse() * D;
  return 0.5 * (info + info.transpose());
}

KeyframeGraph::KeyframeGraph(const KeyframeGraphOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("pose graph: " + e->field + ": " + e->rule);
}

std::size_t KeyframeGraph::loop_closures() const {
  return static_cast<std::size_t>(std::count_if(edges_.begin(), edges_.end(), [](const Edge& e) { return e.loop_closure; }));
}

Eigen::Isometry3d KeyframeGraph::T_map_odom() const {
  if (nodes_.empty()) return Eigen::Isometry3d::Identity();
  return nodes_.back().T_map_sensor * nodes_.back().keyframe.T_odom_sensor.inverse();
}

KeyframeGraphUpdate KeyframeGraph::add(Keyframe keyframe) {
  if (!nodes_.empty() && keyframe.id <= nodes_.back().keyframe.id) {
    throw std::invalid_argument("pose graph: keyframe " + std::to_string(keyframe.id) + " arrived after keyframe " +
                                std::to_string(nodes_.back().keyframe.id) + " (ids must increase)");
  }
  KeyframeGraphUpdate update;
  Node node;
  if (options_.planar) keyframe.T_odom_sensor = flattened(keyframe.T_odom_sensor);
  if (nodes_.empty()) {
    node.T_map_sensor = keyframe.T_odom_sensor;  // the map frame is the odometry frame of the first keyframe
    node.keyframe = std::move(keyframe);
    nodes_.push_back(std::move(node));
    return update;
  }
  const Node& previous = nodes_.back();
  Edge odometry_edge;
  odometry_edge.from = nodes_.size() - 1;
  odometry_edge.to = nodes_.size();
  odometry_edge.T_from_to = previous.keyframe.T_odom_sensor.inverse() * keyframe.T_odom_sensor;
  odometry_edge.covariance = floored_covariance(keyframe.covariance_from_previous, 1e-4, 1e-5);
  node.T_map_sensor = previous.T_map_sensor * odometry_edge.T_from_to;
  if (options_.planar) node.T_map_sensor = flattened(node.T_map_sensor);
  node.keyframe = std::move(keyframe);
  nodes_.push_back(std::move(node));
  edges_.push_back(odometry_edge);

  if (!options_.loop_closure.enabled) return update;
  const std::size_t newest = nodes_.size() - 1;
  const auto& lc = options_.loop_closure;
  std::vector<std::pair<double, std::size_t>> candidates;
  const Eigen::Vector3d here = nodes_[newest].T_map_sensor.translation();
  for (std::size_t i = 0; i + static_cast<std::size_t>(lc.min_keyframe_separation) <= newest; ++i) {
    const double d = (nodes_[i].T_map_sensor.translation() - here).norm();
    if (d <= lc.search_radius_m) candidates.emplace_back(d, i);
  }
  std::sort(candidates.begin(), candidates.end());
  if (candidates.size() > static_cast<std::size_t>(lc.max_candidates)) candidates.resize(static_cast<std::size_t>(lc.max_candidates));
  bool accepted_any = false;
  for (const auto& [distance, old_index] : candidates) {
    auto attempt = try_loop_closure(old_index, newest);
    if (!attempt) continue;
    accepted_any |= attempt->accepted;
    update.attempts.push_back(std::move(*attempt));
  }
  if (accepted_any) optimize(update);
  return update;
}

std::optional<LoopClosureAttempt> KeyframeGraph::try_loop_closure(std::size_t old_index, std::size_t new_index) {
  const auto start = std::chrono::steady_clock::now();
  const auto& lc = options_.loop_closure;
  const Node& old_node = nodes_[old_index];
  const Node& new_node = nodes_[new_index];
  LoopClosureAttempt attempt;
  attempt.old_keyframe = old_node.keyframe.id;
  attempt.new_keyframe = new_node.keyframe.id;
  const Eigen::Isometry3d guess = old_node.T_map_sensor.inverse() * new_node.T_map_sensor;
  RegistrationOptions registration = lc.registration;
  registration.planar = registration.planar || options_.planar;
  const RegistrationResult result = register_d2d(new_node.keyframe.cloud, old_node.keyframe.cloud, guess, registration);
  attempt.T_old_new = result.T_target_source;
  attempt.converged = result.converged;
  const Eigen::Isometry3d correction = guess.inverse() * result.T_target_source;
  attempt.correction_m = correction.translation().norm();
  attempt.correction_rad = Eigen::AngleAxisd(correction.linear()).angle();
  if (!result.converged) {
    attempt.reason = "registration did not converge: " + result.message;
  } else if (attempt.correction_m > lc.max_correction_m || attempt.correction_rad > lc.max_correction_rad) {
    attempt.reason = "correction too large";
  } else {
    attempt.overlap = overlap_fraction(new_node.keyframe.cloud, old_node.keyframe.cloud, result.T_target_source,
                                       lc.overlap_voxel_m);
    if (attempt.overlap < lc.min_overlap) {
      attempt.reason = "overlap too small";
    } else {
      attempt.accepted = true;
      attempt.reason = "accepted";
      Edge edge;
      edge.from = old_index;
      edge.to = new_index;
      edge.T_from_to = options_.planar ? flattened(result.T_target_source) : result.T_target_source;
      edge.covariance = floored_covariance(result.covariance, lc.sigma_min_translation_m, lc.sigma_min_rotation_rad);
      edge.loop_closure = true;
      edges_.push_back(edge);
    }
  }
  attempt.time_ms = elapsed_ms(start);
  return attempt;
}

PoseGraph KeyframeGraph::to_pose_graph() const {
  PoseGraph graph;
  graph.kind = options_.planar ? PoseGraph::Kind::kSE2 : PoseGraph::Kind::kSE3;
  for (std::size_t i = 0; i < nodes_.size(); ++i) {
    PoseGraph::Vertex v;
    v.id = static_cast<int>(i);
    v.T_world_vertex = nodes_[i].T_map_sensor;
    v.fixed = i == 0;
    graph.vertices.push_back(v);
  }
  for (const Edge& e : edges_) {
    PoseGraph::Edge edge;
    edge.from = static_cast<int>(e.from);
    edge.to = static_cast<int>(e.to);
    edge.T_from_to = e.T_from_to;
    edge.information = information_from_covariance(graph.kind, e.covariance);
    graph.edges.push_back(std::move(edge));
  }
  return graph;
}

bool KeyframeGraph::optimize(KeyframeGraphUpdate& update) {
  const auto start = std::chrono::steady_clock::now();
  const OptimizationResult result = pose_graph::optimize(to_pose_graph(), options_.optimizer);
  for (const auto& v : result.graph.vertices) {
    nodes_[static_cast<std::size_t>(v.id)].T_map_sensor = v.T_world_vertex;
  }
  update.optimized = true;
  update.optimize_ms = elapsed_ms(start);
  update.optimizer_message = result.message;
  return result.converged;
}

PointCloud KeyframeGraph::map_cloud(double voxel_m) const {
  PointCloud map;
  map.frame_id = "map";
  for (const Node& node : nodes_) append(map, transformed(node.keyframe.cloud, node.T_map_sensor, "map"));
  return voxel_m > 0 ? voxel_filter(map, voxel_m) : map;
}

}  // namespace semmap::pose_graph
