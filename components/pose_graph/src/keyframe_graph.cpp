#include "semmap/pose_graph/keyframe_graph.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <queue>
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

using Matrix6 = Eigen::Matrix<double, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// Adjoint of T on tangent vectors (translation, rotation): T Exp(xi) T^-1 = Exp(Ad_T xi).
Matrix6 adjoint(const Eigen::Isometry3d& T) {
  Matrix6 A = Matrix6::Zero();
  const Eigen::Matrix3d R = T.linear();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  A.topRightCorner<3, 3>() = skew(T.translation()) * R;
  return A;
}

// A pose with a right-perturbation covariance, composed to first order.
struct UncertainPose {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  Covariance6 covariance = Covariance6::Zero();
};

UncertainPose compose(const UncertainPose& a, const UncertainPose& b) {
  // A Exp(x) B Exp(y) = A B Exp(Ad_{B^-1} x + y)
  const Matrix6 Ad = adjoint(b.T.inverse());
  return {a.T * b.T, Ad * a.covariance * Ad.transpose() + b.covariance};
}

UncertainPose inverse(const UncertainPose& a) {
  // (A Exp(x))^-1 = A^-1 Exp(-Ad_A x)
  const Matrix6 Ad = adjoint(a.T);
  return {a.T.inverse(), Ad * a.covariance * Ad.transpose()};
}

// chi2 quantile of `sigma` normal sigmas for `dof` degrees of freedom (Wilson-Hilferty: within 2 %
// of the exact quantile for 3 and 6 dof at 2-4 sigma).
double chi2_quantile(double sigma, int dof) {
  const double k = dof;
  const double c = 1.0 - 2.0 / (9.0 * k) + sigma * std::sqrt(2.0 / (9.0 * k));
  return k * c * c * c;
}

// g2o's edge error t2v(T_ij^-1 T_i^-1 T_j) against its information (SE2: x, y, yaw; SE3: x, y, z
// and the delta quaternion's vector part, w >= 0), as the optimiser's chi2 stage defines it.
double edge_chi2(PoseGraph::Kind kind, const Eigen::Isometry3d& T_map_i, const Eigen::Isometry3d& T_map_j,
                 const Eigen::Isometry3d& T_ij, const Eigen::MatrixXd& information) {
  const Eigen::Isometry3d D = T_ij.inverse() * (T_map_i.inverse() * T_map_j);
  if (kind == PoseGraph::Kind::kSE2) {
    const Eigen::Vector3d e(D.translation().x(), D.translation().y(), std::atan2(D.linear()(1, 0), D.linear()(0, 0)));
    return e.dot(information * e);
  }
  Eigen::Quaterniond q(D.linear());
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  Eigen::Matrix<double, 6, 1> e;
  e << D.translation(), q.vec();
  return e.dot(information * e);
}

}  // namespace

std::string LoopClosureCounts::summary() const {
  char line[640];
  std::snprintf(line, sizeof line,
                "accepted %zu (%zu disabled by the optimiser), rejected %zu: not converged %zu, correction %zu, "
                "overlap %zu, score %zu, ambiguous %zu, inconsistent %zu; %zu pending; global search: %zu candidates, "
                "accepted %zu (%zu disabled), rejected: score %zu, ambiguous %zu, refinement %zu, overlap %zu, "
                "inconsistent %zu; %zu pending",
                accepted, disabled_by_optimizer, rejected_by_check(), rejected_not_converged, rejected_correction,
                rejected_overlap, rejected_score, rejected_ambiguous, rejected_inconsistent, pending, global.candidates,
                global.accepted, global.disabled_by_optimizer, global.rejected_score, global.rejected_ambiguous,
                global.rejected_refinement, global.rejected_overlap, global.rejected_inconsistent, global.pending);
  return line;
}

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
  if (auto e = require_in_range("consistency_window", consistency_window, 1, 1000)) return e;
  if (auto e = require_in_range("consistency_sigma", consistency_sigma, 0.5, 20.0)) return e;
  if (auto e = require_in_range("consistency_min_gap", consistency_min_gap, 1, consistency_window)) return e;
  if (auto e = require_positive("dcs_phi", dcs_phi)) return e;
  if (auto e = require_in_range("dcs_max_rounds", dcs_max_rounds, 1, 100)) return e;
  if (auto e = require_in_range("dcs_scale_tolerance", dcs_scale_tolerance, 1e-6, 1.0)) return e;
  if (auto e = require_in_range("dcs_disabled_scale", dcs_disabled_scale, 0.0, 1.0)) return e;
  if (auto e = require_non_negative("drift_fraction", drift_fraction)) return e;
  if (auto e = require_non_negative("max_drift_reach_m", max_drift_reach_m)) return e;
  // The reach is the correlative window's half-width, which the search caps at 50 m.
  if (global_search && search_radius_m + max_drift_reach_m > 50.0) {
    return OptionError{"max_drift_reach_m", "search_radius_m + max_drift_reach_m must be at most 50 m"};
  }
  if (auto e = require_in_range("global_max_candidates", global_max_candidates, 1, 100)) return e;
  if (auto e = require_in_range("global_search_every", global_search_every, 1, 1000)) return e;
  if (auto e = require_in_range("submap_keyframes", submap_keyframes, 0, 1000)) return e;
  if (auto e = require_in_range("global_min_score", global_min_score, 0.0, 1.0)) return e;
  if (auto e = require_in_range("global_min_margin", global_min_margin, 0.0, 1.0)) return e;
  if (auto e = require_non_negative("ambiguity_exclusion_m", ambiguity_exclusion_m)) return e;
  if (auto e = require_in_range("ambiguity_exclusion_rad", ambiguity_exclusion_rad, 0.0, M_PI)) return e;
  if (auto e = require_non_negative("global_scan_voxel_m", global_scan_voxel_m)) return e;
  if (auto e = require_positive("global_max_refinement_m", global_max_refinement_m)) return e;
  if (auto e = require_positive("global_max_refinement_rad", global_max_refinement_rad)) return e;
  RegistrationOptions refinement = registration;
  refinement.resolutions_m = global_resolutions_m;
  if (auto e = refinement.Validate(); e && e->field == "resolutions_m") {
    e->field = "global_resolutions_m";
    return e;
  }
  if (auto e = global_correlative.Validate()) {
    e->field = "global_correlative." + e->field;
    return e;
  }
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

  odometry_edges_.push_back(edges_.size());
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
  const std::size_t loops_before = loop_edges_.size();
  const double max_mahalanobis = std::sqrt(chi2_quantile(lc.consistency_sigma, options_.planar ? 3 : 6));
  const auto window = static_cast<std::size_t>(lc.consistency_window);
  const auto consider = [&](Candidate candidate) {
    ++counts_.candidates;
    counts_.global.candidates += candidate.attempt.global_search;
    if (candidate.check != Candidate::Check::kPassed) {
      count_rejection(candidate);
      update.attempts.push_back(std::move(candidate.attempt));
      return;
    }
    // Partners: loops in the graph that the optimiser has not disabled, and waiting candidates of
    // other new keyframes, with both ends within the window. The global search's loops always need
    // one: at its reach a wrong match is far more likely than within search_radius_m.
    const bool needs_partner = lc.verify_consistency || candidate.attempt.global_search;
    double best = std::numeric_limits<double>::infinity();
    for (const std::size_t index : loop_edges_) {
      const Edge& loop = edges_[index];
      if (loop.to + window < newest || loop.scale < lc.dcs_disabled_scale) continue;
      best = std::min(best, cycle_mahalanobis(candidate.edge, loop));
    }
    std::vector<Candidate> partners;
    for (auto it = pending_.begin(); it != pending_.end();) {
      // The same new keyframe registered twice is not an independent registration.
      const double d = it->edge.to == newest ? std::numeric_limits<double>::infinity()
                                             : cycle_mahalanobis(candidate.edge, it->edge);
      best = std::min(best, d);
      if (d > max_mahalanobis) {
        ++it;
        continue;
      }
      it->attempt.consistency_mahalanobis = std::min(it->attempt.consistency_mahalanobis, d);
      partners.push_back(std::move(*it));
      it = pending_.erase(it);
    }
    candidate.attempt.consistency_mahalanobis = best;
    if (needs_partner && best > max_mahalanobis) {
      pending_.push_back(std::move(candidate));
      return;
    }
    for (auto& partner : partners) accept(std::move(partner), update);
    accept(std::move(candidate), update);
  };
  for (const auto& [distance, old_index] : candidates) consider(register_candidate(old_index, newest));
  // The global search, for a new keyframe that no local candidate connected.
  const bool connected =
      loop_edges_.size() > loops_before ||
      std::any_of(pending_.begin(), pending_.end(), [&](const Candidate& c) { return c.edge.to == newest; });
  const bool search_due = newest % static_cast<std::size_t>(lc.global_search_every) == 0;
  if (options_.planar && lc.global_search && !connected && search_due) {
    for (const auto& [old_index, reach_m] : global_candidates(newest)) {
      consider(match_submap(old_index, newest, reach_m));
    }
  }
  // Waiting candidates whose window has passed: no partner can come any more.
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->edge.to + window > newest) {
      ++it;
      continue;
    }
    it->attempt.reason = "no consistent loop candidate within " + std::to_string(window) + " keyframes";
    ++counts_.rejected_inconsistent;
    counts_.global.rejected_inconsistent += it->attempt.global_search;
    update.attempts.push_back(std::move(it->attempt));
    it = pending_.erase(it);
  }
  if (loop_edges_.size() > loops_before) optimize(update, loops_before);
  counts_.pending = pending_.size();
  counts_.global.pending = static_cast<std::size_t>(
      std::count_if(pending_.begin(), pending_.end(), [](const Candidate& c) { return c.attempt.global_search; }));
  update.counts = counts_;
  return update;
}

void KeyframeGraph::count_rejection(const Candidate& candidate) {
  const bool global = candidate.attempt.global_search;
  switch (candidate.check) {
    case Candidate::Check::kNotConverged:
      ++counts_.rejected_not_converged;
      counts_.global.rejected_refinement += global;
      break;
    case Candidate::Check::kCorrection:
      ++counts_.rejected_correction;
      counts_.global.rejected_refinement += global;
      break;
    case Candidate::Check::kOverlap:
      ++counts_.rejected_overlap;
      counts_.global.rejected_overlap += global;
      break;
    case Candidate::Check::kScore:
      ++counts_.rejected_score;
      counts_.global.rejected_score += global;
      break;
    case Candidate::Check::kAmbiguous:
      ++counts_.rejected_ambiguous;
      counts_.global.rejected_ambiguous += global;
      break;
    case Candidate::Check::kPassed:
      break;
  }
}

void KeyframeGraph::accept(Candidate candidate, KeyframeGraphUpdate& update) {
  candidate.attempt.accepted = true;
  candidate.attempt.reason = "accepted";
  loop_edges_.push_back(edges_.size());
  edges_.push_back(candidate.edge);
  ++counts_.accepted;
  counts_.global.accepted += candidate.attempt.global_search;
  update.attempts.push_back(std::move(candidate.attempt));
}

double KeyframeGraph::cycle_mahalanobis(const Edge& a, const Edge& b) const {
  const auto window = static_cast<std::size_t>(options_.loop_closure.consistency_window);
  const auto apart = [](std::size_t x, std::size_t y) { return x > y ? x - y : y - x; };
  if (apart(a.from, b.from) > window || apart(a.to, b.to) > window) return std::numeric_limits<double>::infinity();
  // Neighbouring keyframes see nearly the same: their registrations fail the same way (a slide
  // along a corridor, a twin door) and agree. A partner must be this far along to vouch.
  if (apart(a.to, b.to) < static_cast<std::size_t>(options_.loop_closure.consistency_min_gap)) {
    return std::numeric_limits<double>::infinity();
  }
  // T_from_to along the odometry chain, with its covariance.
  const auto chain = [&](std::size_t from, std::size_t to) {
    UncertainPose p;
    for (std::size_t k = std::min(from, to); k < std::max(from, to); ++k) {
      const Edge& e = edges_[odometry_edges_[k]];
      p = compose(p, {e.T_from_to, e.covariance});
    }
    return from <= to ? p : inverse(p);
  };
  // a.from -a-> a.to -odometry-> b.to -b^-1-> b.from -odometry-> a.from: identity if both are right.
  UncertainPose cycle = compose(compose(compose({a.T_from_to, a.covariance}, chain(a.to, b.to)),
                                        inverse({b.T_from_to, b.covariance})),
                                chain(b.from, a.from));
  Eigen::Matrix<double, 6, 1> xi;
  xi << cycle.T.translation(), Eigen::AngleAxisd(cycle.T.linear()).angle() * Eigen::AngleAxisd(cycle.T.linear()).axis();
  if (options_.planar) {
    const int axes[3] = {0, 1, 5};
    Eigen::Vector3d r;
    Eigen::Matrix3d c;
    for (int i = 0; i < 3; ++i) {
      r(i) = xi(axes[i]);
      for (int j = 0; j < 3; ++j) c(i, j) = cycle.covariance(axes[i], axes[j]);
    }
    const Eigen::LDLT<Eigen::Matrix3d> ldlt(c);
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::numeric_limits<double>::infinity();
    return std::sqrt(std::max(0.0, r.dot(ldlt.solve(r))));
  }
  const Eigen::LDLT<Covariance6> ldlt(cycle.covariance);
  if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return std::numeric_limits<double>::infinity();
  return std::sqrt(std::max(0.0, xi.dot(ldlt.solve(xi))));
}

KeyframeGraph::Candidate KeyframeGraph::register_candidate(std::size_t old_index, std::size_t new_index) const {
  const auto start = std::chrono::steady_clock::now();
  const auto& lc = options_.loop_closure;
  const Node& old_node = nodes_[old_index];
  const Node& new_node = nodes_[new_index];
  Candidate candidate;
  LoopClosureAttempt& attempt = candidate.attempt;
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
    candidate.check = Candidate::Check::kNotConverged;
  } else if (attempt.correction_m > lc.max_correction_m || attempt.correction_rad > lc.max_correction_rad) {
    attempt.reason = "correction too large";
    candidate.check = Candidate::Check::kCorrection;
  } else {
    attempt.overlap = overlap_fraction(new_node.keyframe.cloud, old_node.keyframe.cloud, result.T_target_source,
                                       lc.overlap_voxel_m);
    if (attempt.overlap < lc.min_overlap) {
      attempt.reason = "overlap too small";
      candidate.check = Candidate::Check::kOverlap;
    } else {
      candidate.check = Candidate::Check::kPassed;
      Edge& edge = candidate.edge;
      edge.from = old_index;
      edge.to = new_index;
      edge.T_from_to = options_.planar ? flattened(result.T_target_source) : result.T_target_source;
      edge.covariance = floored_covariance(result.covariance, lc.sigma_min_translation_m, lc.sigma_min_rotation_rad);
      edge.loop_closure = true;
    }
  }
  attempt.time_ms = elapsed_ms(start);
  return candidate;
}

std::vector<double> KeyframeGraph::graph_path_m(std::size_t from) const {
  const double disabled = options_.loop_closure.dcs_disabled_scale;
  std::vector<std::vector<std::pair<std::size_t, double>>> adjacent(nodes_.size());
  for (const Edge& e : edges_) {
    if (e.loop_closure && e.scale < disabled) continue;  // a disabled loop says nothing about the drift
    const double length = e.T_from_to.translation().norm();
    adjacent[e.from].emplace_back(e.to, length);
    adjacent[e.to].emplace_back(e.from, length);
  }
  std::vector<double> path(nodes_.size(), std::numeric_limits<double>::infinity());
  using Item = std::pair<double, std::size_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<>> queue;
  path[from] = 0.0;
  queue.emplace(0.0, from);
  while (!queue.empty()) {
    const auto [d, k] = queue.top();
    queue.pop();
    if (d > path[k]) continue;
    for (const auto& [next, length] : adjacent[k]) {
      if (d + length < path[next]) {
        path[next] = d + length;
        queue.emplace(path[next], next);
      }
    }
  }
  return path;
}

std::vector<std::pair<std::size_t, double>> KeyframeGraph::global_candidates(std::size_t new_index) const {
  const auto& lc = options_.loop_closure;
  const std::vector<double> path = graph_path_m(new_index);
  const Eigen::Vector3d here = nodes_[new_index].T_map_sensor.translation();
  struct Ranked {
    double distance_over_reach;
    std::size_t index;
    double reach_m;
  };
  std::vector<Ranked> ranked;
  for (std::size_t i = 0; i + static_cast<std::size_t>(lc.min_keyframe_separation) <= new_index; ++i) {
    const double reach = lc.search_radius_m + std::min(lc.drift_fraction * path[i], lc.max_drift_reach_m);
    const double d = (nodes_[i].T_map_sensor.translation() - here).norm();
    if (d <= reach) ranked.push_back({d / reach, i, reach});
  }
  std::sort(ranked.begin(), ranked.end(),
            [](const Ranked& a, const Ranked& b) { return a.distance_over_reach < b.distance_over_reach; });
  // One submap per stretch of the old trajectory: a neighbour's submap is mostly the same.
  std::vector<std::pair<std::size_t, double>> chosen;
  const auto k = static_cast<std::size_t>(lc.submap_keyframes);
  for (const Ranked& r : ranked) {
    if (chosen.size() >= static_cast<std::size_t>(lc.global_max_candidates)) break;
    const bool covered = std::any_of(chosen.begin(), chosen.end(), [&](const auto& c) {
      return (c.first > r.index ? c.first - r.index : r.index - c.first) <= k;
    });
    if (!covered) chosen.emplace_back(r.index, r.reach_m);
  }
  return chosen;
}

KeyframeGraph::Candidate KeyframeGraph::match_submap(std::size_t old_index, std::size_t new_index,
                                                     double reach_m) const {
  const auto start = std::chrono::steady_clock::now();
  const auto& lc = options_.loop_closure;
  const Node& old_node = nodes_[old_index];
  const Node& new_node = nodes_[new_index];
  Candidate candidate;
  LoopClosureAttempt& attempt = candidate.attempt;
  attempt.old_keyframe = old_node.keyframe.id;
  attempt.new_keyframe = new_node.keyframe.id;
  attempt.global_search = true;
  attempt.reach_m = reach_m;
  // The submap: the old keyframe and its neighbours along the graph, in the old keyframe's frame
  // (the estimates are locally right even where the map is bent), older than the separation.
  const Eigen::Isometry3d T_old_map = old_node.T_map_sensor.inverse();
  const auto k = static_cast<std::size_t>(lc.submap_keyframes);
  const std::size_t last =
      std::min(old_index + k, new_index - static_cast<std::size_t>(lc.min_keyframe_separation));
  std::vector<PointCloud> clouds;
  for (std::size_t j = old_index > k ? old_index - k : 0; j <= last; ++j) {
    clouds.push_back(transformed(nodes_[j].keyframe.cloud, T_old_map * nodes_[j].T_map_sensor, "submap"));
  }
  PointCloud submap;
  std::vector<const PointCloud*> rays;
  for (const PointCloud& c : clouds) {
    append(submap, c);
    rays.push_back(&c);
  }
  CorrelativeOptions correlative = lc.global_correlative;
  correlative.window_xy_m = std::min(50.0, reach_m);
  const LikelihoodGrid2D grid(submap, rays, correlative);
  const Eigen::Isometry3d guess = T_old_map * new_node.T_map_sensor;
  // The search's cost is linear in the points: one per cell of the raster is all it can tell apart.
  const PointCloud scan = lc.global_scan_voxel_m > 0 ? voxel_filter(new_node.keyframe.cloud, lc.global_scan_voxel_m)
                                                     : new_node.keyframe.cloud;
  const CorrelativeResult match = correlative_match_2d(scan, grid, guess);
  attempt.match_score = match.score;
  attempt.T_old_new = match.T_map_scan;
  const auto finish = [&](Candidate::Check check, std::string reason) {
    candidate.check = check;
    attempt.reason = std::move(reason);
    attempt.time_ms = elapsed_ms(start);
    return candidate;
  };
  if (!match.found || match.score < lc.global_min_score) return finish(Candidate::Check::kScore, "match score too low");
  // Unambiguous: no pose more than ambiguity_exclusion_m or ambiguity_exclusion_rad from the match
  // scores within global_min_margin of it. The search prunes by that margin, so an unambiguous
  // match costs little more than finding it again. Centred on the match's yaw: the search's
  // separation does not wrap round the circle.
  CorrelativeCandidateOptions second;
  second.count = 2;
  second.min_separation_m = lc.ambiguity_exclusion_m;
  second.min_separation_rad = lc.ambiguity_exclusion_rad;
  second.max_objective_gap = lc.global_min_margin;
  Eigen::Isometry3d centred = guess;
  centred.linear() = match.T_map_scan.linear();
  const std::vector<CorrelativeResult> answers = correlative_candidates_2d(scan, grid, centred, second);
  if (answers.size() > 1) {
    attempt.runner_up_score = answers[1].score;
    return finish(Candidate::Check::kAmbiguous, "another pose scores nearly as well");
  }
  RegistrationOptions registration = lc.registration;
  registration.resolutions_m = lc.global_resolutions_m;
  registration.planar = true;
  const RegistrationResult refined = register_d2d(new_node.keyframe.cloud, submap, match.T_map_scan, registration);
  const Eigen::Isometry3d refinement = match.T_map_scan.inverse() * refined.T_target_source;
  if (!refined.converged || refinement.translation().norm() > lc.global_max_refinement_m ||
      Eigen::AngleAxisd(refinement.linear()).angle() > lc.global_max_refinement_rad) {
    return finish(Candidate::Check::kNotConverged, "D2D refinement did not converge near the match");
  }
  attempt.T_old_new = refined.T_target_source;
  attempt.converged = true;
  const Eigen::Isometry3d correction = guess.inverse() * refined.T_target_source;
  attempt.correction_m = correction.translation().norm();
  attempt.correction_rad = Eigen::AngleAxisd(correction.linear()).angle();
  attempt.overlap = overlap_fraction(new_node.keyframe.cloud, submap, refined.T_target_source, lc.overlap_voxel_m);
  if (attempt.overlap < lc.min_overlap) return finish(Candidate::Check::kOverlap, "overlap too small");
  Edge& edge = candidate.edge;
  edge.from = old_index;
  edge.to = new_index;
  edge.T_from_to = flattened(refined.T_target_source);
  edge.covariance = floored_covariance(refined.covariance, lc.sigma_min_translation_m, lc.sigma_min_rotation_rad);
  edge.loop_closure = true;
  edge.global_search = true;
  return finish(Candidate::Check::kPassed, "");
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
    if (e.loop_closure) edge.information *= e.scale * e.scale;
    graph.edges.push_back(std::move(edge));
  }
  return graph;
}

bool KeyframeGraph::optimize(KeyframeGraphUpdate& update, std::size_t first_new_loop) {
  const auto start = std::chrono::steady_clock::now();
  const auto& lc = options_.loop_closure;
  // A global-search loop corrects metres and tens of degrees that the odometry chain holds on to;
  // re-weighted at once, each round would give it back a little (its scale falls, the chain pulls,
  // its residual grows) until DCS had switched it off. Verified (a high, unambiguous score and a
  // consistent partner), it keeps its full weight until the graph has settled around it.
  const auto entering_at_full_weight = [&](std::size_t k) {
    return lc.global_full_weight_on_entry && k >= first_new_loop && edges_[loop_edges_[k]].global_search;
  };
  OptimizerOptions optimizer = options_.optimizer;
  if (lc.dcs) optimizer.robust_loss = false;  // the scales are the robust kernel; Huber on top would count twice
  const PoseGraph::Kind kind = options_.planar ? PoseGraph::Kind::kSE2 : PoseGraph::Kind::kSE3;
  bool converged = false;
  for (int round = 0; round < (lc.dcs ? lc.dcs_max_rounds : 1); ++round) {
    const OptimizationResult result = pose_graph::optimize(to_pose_graph(), optimizer);
    for (const auto& v : result.graph.vertices) nodes_[static_cast<std::size_t>(v.id)].T_map_sensor = v.T_world_vertex;
    converged = result.converged;
    update.optimizer_message = result.message;
    ++update.optimizer_rounds;
    // s = min(1, 2 phi / (phi + chi2)) under the measured information at this optimum (Agarwal et al.,
    // eq. 13, the closed-form switch of switchable constraints); re-optimise until no s moves.
    double largest_change = 0.0;
    for (std::size_t k = 0; k < loop_edges_.size(); ++k) {
      Edge& e = edges_[loop_edges_[k]];
      e.chi2 = edge_chi2(kind, nodes_[e.from].T_map_sensor, nodes_[e.to].T_map_sensor, e.T_from_to,
                         information_from_covariance(kind, e.covariance));
      if (!lc.dcs) continue;
      if (entering_at_full_weight(k)) continue;
      const double scale = std::min(1.0, 2.0 * lc.dcs_phi / (lc.dcs_phi + e.chi2));
      largest_change = std::max(largest_change, std::abs(scale - e.scale));
      e.scale = scale;
    }
    if (largest_change <= lc.dcs_scale_tolerance) break;
  }
  counts_.disabled_by_optimizer = static_cast<std::size_t>(std::count_if(
      loop_edges_.begin(), loop_edges_.end(), [&](std::size_t i) { return edges_[i].scale < lc.dcs_disabled_scale; }));
  counts_.global.disabled_by_optimizer = static_cast<std::size_t>(
      std::count_if(loop_edges_.begin(), loop_edges_.end(),
                    [&](std::size_t i) { return edges_[i].global_search && edges_[i].scale < lc.dcs_disabled_scale; }));
  update.optimized = true;
  update.optimize_ms = elapsed_ms(start);
  return converged;
}

PointCloud KeyframeGraph::map_cloud(double voxel_m) const {
  PointCloud map;
  map.frame_id = "map";
  for (const Node& node : nodes_) append(map, transformed(node.keyframe.cloud, node.T_map_sensor, "map"));
  return voxel_m > 0 ? voxel_filter(map, voxel_m) : map;
}

}  // namespace semmap::pose_graph
