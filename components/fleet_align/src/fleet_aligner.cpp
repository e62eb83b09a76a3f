#include "semmap/fleet_align/fleet_aligner.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <set>
#include <sstream>
#include <stdexcept>
#include <unordered_map>

#include "semmap/pose_graph/keyframe_graph.hpp"

namespace semmap::fleet_align {
namespace {

double ms_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
}

std::vector<NdtGrid> grids_of(const PointCloud& cloud, const RegistrationOptions& options) {
  std::vector<NdtGrid> grids;
  for (double r : options.resolutions_m) grids.emplace_back(cloud, grid_options_for(options, r));
  return grids;
}

}  // namespace

const char* to_string(AlignmentStatus status) {
  switch (status) {
    case AlignmentStatus::kAligned: return "aligned";
    case AlignmentStatus::kTooFewKeyframes: return "too few keyframes";
    case AlignmentStatus::kNoAcceptedMatch: return "no accepted match";
    case AlignmentStatus::kTooFewConsistent: return "too few consistent matches";
    case AlignmentStatus::kAmbiguous: return "ambiguous";
    case AlignmentStatus::kFarFromPrior: return "far from the prior";
    case AlignmentStatus::kCancelled: return "cancelled";
  }
  return "unknown";
}

std::optional<OptionError> FleetAlignOptions::Validate() const {
  if (auto e = descriptor.Validate()) return OptionError{"descriptor." + e->field, e->rule};
  if (auto e = require_in_range("keyframe_stride", keyframe_stride, 1, 1000)) return e;
  if (auto e = require_in_range("nearest_candidates", nearest_candidates, 1, 100)) return e;
  if (auto e = require_positive("max_registrations", max_registrations)) return e;
  if (auto e = require_positive("min_keyframes", min_keyframes)) return e;
  if (auto e = require_in_range("yaw_hypothesis_step_deg", yaw_hypothesis_step_deg, 1.0, 360.0)) return e;
  if (auto e = registration.Validate()) return OptionError{"registration." + e->field, e->rule};
  if (auto e = require_in_range("min_overlap", min_overlap, 0.0, 1.0)) return e;
  if (auto e = require_positive("overlap_voxel_m", overlap_voxel_m)) return e;
  if (auto e = require_positive("prior_search_radius_m", prior_search_radius_m)) return e;
  if (auto e = require_in_range("prior_nearest_candidates", prior_nearest_candidates, 1, 100)) return e;
  if (auto e = require_positive("prior_min_consistent_matches", prior_min_consistent_matches)) return e;
  if (auto e = require_positive("prior_max_offset_m", prior_max_offset_m)) return e;
  if (auto e = require_in_range("prior_max_offset_deg", prior_max_offset_deg, 0.0, 180.0)) return e;
  if (auto e = cluster.Validate()) return OptionError{"cluster." + e->field, e->rule};
  if (auto e = require_positive("min_consistent_matches", min_consistent_matches)) return e;
  if (auto e = require_in_range("max_ambiguity_ratio", max_ambiguity_ratio, 0.0, 1.0)) return e;
  if (auto e = require_positive("sigma_min_translation_m", sigma_min_translation_m)) return e;
  if (auto e = require_positive("sigma_min_rotation_rad", sigma_min_rotation_rad)) return e;
  if (auto e = require_positive("chain_sigma_translation_m", chain_sigma_translation_m)) return e;
  if (auto e = require_positive("chain_sigma_rotation_rad", chain_sigma_rotation_rad)) return e;
  if (auto e = optimizer.Validate()) return OptionError{"optimizer." + e->field, e->rule};
  return std::nullopt;
}

FleetAligner::FleetAligner(const FleetAlignOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("fleet_align: " + e->field + ": " + e->rule);
}

void FleetAligner::add_keyframe(const std::string& robot_id, AlignmentKeyframe keyframe) {
  places::NdtHistogram descriptor = places::ndt_histogram(keyframe.cloud, options_.descriptor);
  add_keyframe(robot_id, std::move(keyframe), std::move(descriptor));
}

void FleetAligner::add_keyframe(const std::string& robot_id, AlignmentKeyframe keyframe,
                                places::NdtHistogram descriptor) {
  if (robot_id.empty()) throw std::invalid_argument("fleet_align: empty robot id");
  Robot& robot = robots_[robot_id];
  if (!robot.keyframes.empty() && keyframe.id <= robot.keyframes.back().keyframe.id) {
    throw std::invalid_argument("fleet_align: robot " + robot_id + ": keyframe " + std::to_string(keyframe.id) +
                                " after keyframe " + std::to_string(robot.keyframes.back().keyframe.id) +
                                " (ids must increase)");
  }
  StoredKeyframe stored;
  stored.descriptor = std::move(descriptor);
  stored.keyframe = std::move(keyframe);
  robot.keyframes.push_back(std::move(stored));
  robot.graph.reset();  // a graph given earlier no longer covers every keyframe
}

void FleetAligner::set_pose_graph(const std::string& robot_id, PoseGraph graph) {
  auto it = robots_.find(robot_id);
  const std::size_t have = it == robots_.end() ? 0 : it->second.keyframes.size();
  if (graph.vertices.size() != have) {
    throw std::invalid_argument("fleet_align: robot " + robot_id + ": pose graph has " +
                                std::to_string(graph.vertices.size()) + " vertices for " + std::to_string(have) +
                                " keyframes");
  }
  for (std::size_t k = 0; k < have; ++k) it->second.keyframes[k].keyframe.T_map_sensor = graph.vertices[k].T_world_vertex;
  it->second.graph = std::move(graph);
}

std::size_t FleetAligner::keyframes(const std::string& robot_id) const {
  auto it = robots_.find(robot_id);
  return it == robots_.end() ? 0 : it->second.keyframes.size();
}

PoseGraph FleetAligner::graph_of(const Robot& robot) const {
  if (robot.graph) return *robot.graph;
  std::vector<Eigen::Isometry3d> poses;
  for (const auto& k : robot.keyframes) poses.push_back(k.keyframe.T_map_sensor);
  return chain_graph(poses, options_.planar ? PoseGraph::Kind::kSE2 : PoseGraph::Kind::kSE3,
                     options_.chain_sigma_translation_m, options_.chain_sigma_rotation_rad);
}

AlignmentOutcome FleetAligner::align(const std::string& reference_id, const std::string& robot_id,
                                     const std::optional<Eigen::Isometry3d>& prior_T_a_b,
                                     const std::function<bool()>& cancelled) const {
  const auto start = std::chrono::steady_clock::now();
  if (reference_id == robot_id) throw std::invalid_argument("fleet_align: robot " + robot_id + " aligned to itself");
  const auto ia = robots_.find(reference_id);
  const auto ib = robots_.find(robot_id);
  if (ia == robots_.end()) throw std::invalid_argument("fleet_align: unknown robot " + reference_id);
  if (ib == robots_.end()) throw std::invalid_argument("fleet_align: unknown robot " + robot_id);
  const Robot& a = ia->second;
  const Robot& b = ib->second;
  AlignmentOutcome outcome;
  AlignmentReport& report = outcome.report;
  report.keyframes_a = a.keyframes.size();
  report.keyframes_b = b.keyframes.size();
  const auto min_keyframes = static_cast<std::size_t>(options_.min_keyframes);
  if (a.keyframes.size() < min_keyframes || b.keyframes.size() < min_keyframes) {
    report.status = AlignmentStatus::kTooFewKeyframes;
    report.reason = "too few keyframes: " + reference_id + " has " + std::to_string(a.keyframes.size()) + ", " +
                    robot_id + " has " + std::to_string(b.keyframes.size()) + ", " +
                    std::to_string(min_keyframes) + " needed";
    report.match_ms = ms_since(start);
    return outcome;
  }

  // 1. Candidate pairs for every stride-th keyframe: the nearest reference keyframes by descriptor,
  // or, with a prior, by distance from its place under the prior.
  struct Candidate {
    double distance;  // descriptor distance, or metres under the prior
    std::size_t ka, kb;
    std::optional<Eigen::Isometry3d> guess;  // T_Ai_Bj under the prior
  };
  std::vector<Candidate> candidates;
  // Near a prior every keyframe is tried: only the few at the reference's edge overlap it.
  const std::size_t stride = prior_T_a_b ? 1 : static_cast<std::size_t>(options_.keyframe_stride);
  for (std::size_t kb = 0; kb < b.keyframes.size(); kb += stride) {
    if (b.keyframes[kb].descriptor.cells == 0) continue;  // an empty scan matches nothing
    std::vector<Candidate> nearest;
    const std::optional<Eigen::Isometry3d> T_a_bk =
        prior_T_a_b ? std::optional<Eigen::Isometry3d>(*prior_T_a_b * b.keyframes[kb].keyframe.T_map_sensor) : std::nullopt;
    for (std::size_t ka = 0; ka < a.keyframes.size(); ++ka) {
      if (a.keyframes[ka].descriptor.cells == 0) continue;
      if (T_a_bk) {
        const Eigen::Isometry3d& T_a_ak = a.keyframes[ka].keyframe.T_map_sensor;
        const double d = (T_a_ak.translation() - T_a_bk->translation()).norm();
        if (d <= options_.prior_search_radius_m) nearest.push_back({d, ka, kb, T_a_ak.inverse() * *T_a_bk});
      } else {
        nearest.push_back({places::histogram_distance(a.keyframes[ka].descriptor.bins, b.keyframes[kb].descriptor.bins),
                           ka, kb, std::nullopt});
      }
    }
    const std::size_t keep = std::min(
        nearest.size(), static_cast<std::size_t>(prior_T_a_b ? options_.prior_nearest_candidates : options_.nearest_candidates));
    std::partial_sort(nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep), nearest.end(),
                      [](const Candidate& x, const Candidate& y) { return x.distance < y.distance; });
    candidates.insert(candidates.end(), nearest.begin(), nearest.begin() + static_cast<std::ptrdiff_t>(keep));
  }
  std::stable_sort(candidates.begin(), candidates.end(),
                   [](const Candidate& x, const Candidate& y) { return x.distance < y.distance; });
  if (candidates.size() > static_cast<std::size_t>(options_.max_registrations)) {
    candidates.resize(static_cast<std::size_t>(options_.max_registrations));
  }

  // 2. Registration from every yaw hypothesis; the best-overlapping converged one is kept.
  RegistrationOptions registration = options_.registration;
  registration.planar = registration.planar || options_.planar;
  std::unordered_map<std::size_t, std::vector<NdtGrid>> grids_a, grids_b;
  const auto grids = [&](std::unordered_map<std::size_t, std::vector<NdtGrid>>& cache, const Robot& robot,
                         std::size_t k) -> const std::vector<NdtGrid>& {
    auto it = cache.find(k);
    if (it == cache.end()) it = cache.emplace(k, grids_of(robot.keyframes[k].keyframe.cloud, registration)).first;
    return it->second;
  };
  const double step_rad = options_.yaw_hypothesis_step_deg * M_PI / 180.0;
  const int hypotheses = std::max(1, static_cast<int>(std::lround(360.0 / options_.yaw_hypothesis_step_deg)));
  std::vector<FrameHypothesis> frames;
  std::vector<std::size_t> frame_pair;  // frames[i] came from report.pairs[frame_pair[i]]
  for (const Candidate& candidate : candidates) {
    if (cancelled && cancelled()) {
      report.status = AlignmentStatus::kCancelled;
      report.reason = "cancelled after " + std::to_string(report.pairs.size()) + " pair registrations";
      report.match_ms = ms_since(start);
      return outcome;
    }
    const StoredKeyframe& ka = a.keyframes[candidate.ka];
    const StoredKeyframe& kb = b.keyframes[candidate.kb];
    PairRegistration pair;
    pair.keyframe_a = candidate.ka;
    pair.keyframe_b = candidate.kb;
    pair.descriptor_distance = candidate.distance;
    pair.reason = "no yaw hypothesis converged";
    // A wall seen at azimuth alpha_a in a's sensor frame and alpha_b in b's: yaw of b in a = alpha_a - alpha_b.
    const double base_yaw = ka.descriptor.dominant_azimuth_rad - kb.descriptor.dominant_azimuth_rad;
    for (int h = 0; h < (candidate.guess ? 1 : hypotheses); ++h) {
      const double yaw = candidate.guess ? yaw_of(*candidate.guess) : base_yaw + h * step_rad;
      Eigen::Isometry3d guess = Eigen::Isometry3d::Identity();
      guess.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
      if (candidate.guess) guess = *candidate.guess;
      const RegistrationResult r = register_d2d(grids(grids_b, b, candidate.kb), grids(grids_a, a, candidate.ka),
                                                guess, registration);
      if (!r.converged) continue;
      const double overlap = pose_graph::overlap_fraction(kb.keyframe.cloud, ka.keyframe.cloud, r.T_target_source,
                                                          options_.overlap_voxel_m);
      if (!pair.converged || overlap > pair.overlap) {
        pair.converged = true;
        pair.overlap = overlap;
        pair.score = r.score;
        pair.initial_yaw_rad = std::remainder(yaw, 2.0 * M_PI);
        pair.T_a_b = r.T_target_source;
        pair.covariance = r.covariance;
      }
    }
    if (pair.converged) {
      pair.accepted = pair.overlap >= options_.min_overlap;
      pair.reason = pair.accepted ? "accepted" : "overlap too small";
    }
    if (pair.accepted) {
      FrameHypothesis f;
      f.T_a_b = levelled(ka.keyframe.T_map_sensor * pair.T_a_b * kb.keyframe.T_map_sensor.inverse());
      f.place_m = kb.keyframe.T_map_sensor.translation();
      frames.push_back(f);
      frame_pair.push_back(report.pairs.size());
      ++report.accepted;
    }
    report.pairs.push_back(std::move(pair));
  }
  report.registrations = report.pairs.size();

  // 3. The frame many distinct places agree on.
  const std::vector<HypothesisCluster> clusters = cluster_hypotheses(frames, options_.cluster);
  report.clusters = clusters.size();
  for (std::size_t c = 0; c < std::min<std::size_t>(5, clusters.size()); ++c) {
    report.strongest_clusters.push_back({clusters[c].T_a_b, clusters[c].members.size(), clusters[c].distinct_places});
  }
  std::ostringstream counts;
  counts << report.registrations << " pairs registered" << (prior_T_a_b ? " near the prior" : "") << ", "
         << report.accepted << " accepted";
  if (clusters.empty()) {
    report.status = AlignmentStatus::kNoAcceptedMatch;
    counts << " (min_overlap " << options_.min_overlap << ")";
    report.reason = "no accepted match: " + counts.str();
    report.match_ms = ms_since(start);
    return outcome;
  }
  const HypothesisCluster& best = clusters.front();
  report.best_cluster_matches = best.members.size();
  report.best_cluster_places = best.distinct_places;
  const HypothesisCluster* rival = rival_cluster(clusters, options_.cluster);
  report.runner_up_places = rival ? rival->distinct_places : 0;
  counts << ", " << clusters.size() << " frame clusters; the best has " << best.members.size() << " matches at "
         << best.distinct_places << " distinct places, the runner-up " << report.runner_up_places;
  report.match_ms = ms_since(start);
  if (prior_T_a_b) {
    // Near the prior the evidence asked is that registration confirms it: a restarted robot's first
    // keyframes see what its last ones saw, and a few metres on they overlap the reference too
    // little to make the distinct places asked below. A slide by a bay would land far from the prior.
    const Eigen::Isometry3d offset = prior_T_a_b->inverse() * best.T_a_b;
    const double offset_m = offset.translation().norm();
    const double offset_deg = std::abs(yaw_of(offset)) * 180.0 / M_PI;
    const std::size_t rival_matches = rival ? rival->members.size() : 0;
    // Pairs of one keyframe of b with neighbouring reference keyframes are one piece of evidence.
    std::set<std::size_t> keyframes_b;
    for (std::size_t m : best.members) keyframes_b.insert(report.pairs[frame_pair[m]].keyframe_b);
    counts << " of " << keyframes_b.size() << " keyframes (" << std::fixed << std::setprecision(2) << offset_m
           << " m, " << offset_deg << " deg from the prior)";
    if (keyframes_b.size() < static_cast<std::size_t>(options_.prior_min_consistent_matches)) {
      report.status = AlignmentStatus::kTooFewConsistent;
      report.reason = "too few consistent matches: " + counts.str() + " (" +
                      std::to_string(options_.prior_min_consistent_matches) + " keyframes needed near the prior)";
      return outcome;
    }
    if (offset_m > options_.prior_max_offset_m || offset_deg > options_.prior_max_offset_deg) {
      report.status = AlignmentStatus::kFarFromPrior;
      report.reason = "far from the prior: " + counts.str();
      return outcome;
    }
    if (static_cast<double>(rival_matches) >= options_.max_ambiguity_ratio * static_cast<double>(best.members.size())) {
      report.status = AlignmentStatus::kAmbiguous;
      report.reason = "ambiguous: " + counts.str() + " (a rival frame has " + std::to_string(rival_matches) + " matches)";
      return outcome;
    }
  } else {
    if (best.distinct_places < static_cast<std::size_t>(options_.min_consistent_matches)) {
      report.status = AlignmentStatus::kTooFewConsistent;
      report.reason = "too few consistent matches: " + counts.str() + " (" +
                      std::to_string(options_.min_consistent_matches) + " places needed)";
      return outcome;
    }
    if (static_cast<double>(report.runner_up_places) >=
        options_.max_ambiguity_ratio * static_cast<double>(best.distinct_places)) {
      report.status = AlignmentStatus::kAmbiguous;
      counts << " (the runner-up must stay below " << options_.max_ambiguity_ratio << " of the best)";
      report.reason = "ambiguous: " + counts.str();
      return outcome;
    }
  }

  // 4. Both graphs and the consistent edges, optimised together.
  std::vector<InterRobotEdge> edges;
  for (std::size_t m : best.members) {
    PairRegistration& pair = report.pairs[frame_pair[m]];
    pair.consistent = true;
    edges.push_back({pair.keyframe_a, pair.keyframe_b, pair.T_a_b,
                     pose_graph::floored_covariance(pair.covariance, options_.sigma_min_translation_m,
                                                    options_.sigma_min_rotation_rad)});
  }
  const JointResult joint = optimize_joint(graph_of(a), graph_of(b), edges, best.T_a_b, options_.optimizer);
  report.optimize_ms = joint.time_ms;
  report.optimizer_message = joint.message;
  report.status = AlignmentStatus::kAligned;
  report.reason = "aligned: " + counts.str();
  Alignment alignment;
  alignment.T_fleet_robot = joint.T_a_b;
  alignment.T_fleet_robot_cluster = best.T_a_b;
  alignment.T_fleet_keyframes_reference = joint.T_a_keyframes_a;
  alignment.T_fleet_keyframes_robot = joint.T_a_keyframes_b;
  alignment.inter_robot_edges = edges.size();
  outcome.alignment = std::move(alignment);
  return outcome;
}

}  // namespace semmap::fleet_align
