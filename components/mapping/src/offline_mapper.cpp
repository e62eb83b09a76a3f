#include "semmap/mapping/offline_mapper.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

namespace semmap::mapping {

std::optional<OptionError> MappingOptions::Validate() const {
  if (auto e = odometry.Validate()) {
    e->field = "odometry." + e->field;
    return e;
  }
  if (auto e = hypotheses.Validate()) {
    e->field = "odometry.hypotheses." + e->field;
    return e;
  }
  if (auto e = graph.Validate()) {
    e->field = "pose_graph." + e->field;
    return e;
  }
  if (auto e = require_non_negative("map_voxel_m", map_voxel_m)) return e;
  return std::nullopt;
}

MappingOptions planar_laser_defaults() {
  MappingOptions o;
  o.odometry.registration.planar = true;
  o.odometry.registration.min_points_per_cell = 3;
  o.odometry.voxel_m = 0.0;
  o.odometry.min_range_m = 0.1;
  o.odometry.keyframe_translation_m = 0.5;
  o.odometry.local_map_keyframes = 10;
  // The motion prior is constant velocity per scan; CARMEN logs keep a scan every ~1 m or ~30 deg
  // (intel: 3.4 s apart, the constant-velocity guess off by > 30 deg / 1 m at 5 % of the scans), so
  // a tight prior (0.1 m, 0.02 rad) held the odometry at a wrong prediction. Weak prior, and a
  // correlative search around the prediction before D2D (correlative_2d.hpp).
  o.odometry.prior_sigma_translation_m = 0.3;
  o.odometry.prior_sigma_rotation_rad = 0.2;
  o.odometry.correlative_2d = true;
  // The search window covers a whole scan's motion off the constant-velocity guess: these logs turn
  // up to 35 deg (intel) and 80 deg (others) between two scans, and the guess is off by up to twice
  // that at every start and stop. Branch and bound keeps the wide window cheap. Free space scored
  // against: a wall put where the local map's rays saw nothing loses to one put where nothing was
  // seen (intel 590: a cross junction turned by 84 deg scored 0.91 against the truth's 0.84 on
  // positive evidence only). Chosen on intel and freiburg-079 (docs/methods/mapping.md).
  o.odometry.correlative.window_xy_m = 3.0;
  o.odometry.correlative.window_yaw_rad = 100.0 * M_PI / 180.0;
  o.odometry.correlative.free_space_penalty = 0.5;
  // Where two poses fit a scan nearly alike (within 0.05 per point), both are followed and the
  // following scans decide (multi_hypothesis_odometry.hpp): a greedy choice took a wrong door or
  // turn once or twice per log and the map never recovered. Three branches, chosen before the
  // logs were run with it; intel and freiburg-079 unchanged (0.081 -> 0.079, 0.076 -> 0.079 m).
  o.hypotheses.max_hypotheses = 3;
  // Where the constant-velocity guess turns more than 20 deg, a branch may also start from a search
  // around the last pose: a fast turn followed by a stop (or a log that dropped every second scan)
  // leaves the guess a whole turn off. Chosen on the robustness suite's every-second-scan runs of
  // all six logs (docs/methods/mapping.md#several-hypotheses).
  o.odometry.still_seed_turn_rad = 20.0 * M_PI / 180.0;
  o.graph.planar = true;
  o.graph.loop_closure.registration.planar = true;
  o.graph.loop_closure.registration.min_points_per_cell = 3;
  o.graph.loop_closure.overlap_voxel_m = 0.2;
  o.graph.loop_closure.min_keyframe_separation = 30;
  o.graph.loop_closure.search_radius_m = 3.0;
  o.graph.loop_closure.max_correction_m = 3.0;  // laser-only odometry of the CARMEN logs drifts metres between revisits
  o.map_voxel_m = 0.05;
  return o;
}

namespace {
const MappingOptions& validated(const MappingOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("mapping: " + e->field + ": " + e->rule);
  return options;
}
}  // namespace

OfflineMapper::OfflineMapper(const MappingOptions& options)
    : options_(validated(options)), odometry_(options.odometry, options.hypotheses), graph_(options.graph) {}

void OfflineMapper::add(const ScanInput& input) {
  ++scans_added_;
  const auto start = std::chrono::steady_clock::now();
  const std::vector<odometry::DecidedStep> decided = odometry_.process(input.scan, input.wheel_T_odom_sensor);
  // Every branch's registrations, not only the decided steps' own time.
  odometry_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  for (const odometry::DecidedStep& d : decided) add_decided(d);
}

void OfflineMapper::add_decided(const odometry::DecidedStep& decided) {
  const odometry::OdometryStep& step = decided.step;
  if (step.match_score >= 0) match_scores_.emplace_back(decided.scan_index, step.match_score);
  d2d_rejected_ += step.d2d_rejected;
  if (graph_.nodes().empty() && !step.keyframe) {  // no keyframe yet: the scan had no points
    ++not_registered_;
    return;
  }
  if (!step.registered && !step.keyframe) ++not_registered_;
  if (step.keyframe) {
    const auto start = std::chrono::steady_clock::now();
    pose_graph::KeyframeGraphUpdate update = graph_.add(*step.keyframe);
    graph_ms_ += std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    for (auto& attempt : update.attempts) attempts_.push_back(std::move(attempt));
  }
  const auto& keyframe = graph_.nodes().back().keyframe;
  ScanRecord record;
  record.stamp_ns = step.stamp_ns;
  record.input_index = decided.scan_index;
  record.keyframe = graph_.nodes().size() - 1;
  record.T_keyframe_sensor = keyframe.T_odom_sensor.inverse() * step.T_odom_sensor;
  record.T_odom_sensor = step.T_odom_sensor;
  scans_.push_back(record);
}

MappingResult OfflineMapper::finish() {
  for (const odometry::DecidedStep& d : odometry_.finish()) add_decided(d);
  MappingResult result;
  const auto& nodes = graph_.nodes();
  for (const ScanRecord& s : scans_) {
    result.scan_poses.push_back({s.stamp_ns, nodes[s.keyframe].T_map_sensor * s.T_keyframe_sensor});
    result.odometry_poses.push_back({s.stamp_ns, s.T_odom_sensor});
    result.scan_input_indices.push_back(s.input_index);
  }
  for (const auto& node : nodes) {
    result.keyframe_poses.push_back({node.keyframe.stamp_ns, node.T_map_sensor});
    result.keyframe_clouds.push_back(node.keyframe.cloud);
  }
  if (!nodes.empty()) {
    result.graph = graph_.to_pose_graph();
    result.map = graph_.map_cloud(options_.map_voxel_m);
  }
  result.loop_closure_attempts = attempts_;
  result.scans = scans_added_;
  result.scans_not_registered = not_registered_;
  result.loop_closures = graph_.loop_closures();
  result.loop_closure_counts = graph_.loop_closure_counts();
  std::vector<std::pair<std::size_t, double>> by_score = match_scores_;
  std::stable_sort(by_score.begin(), by_score.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  result.weak_matches = static_cast<std::size_t>(std::count_if(
      by_score.begin(), by_score.end(), [](const auto& m) { return m.second < MappingResult::kWeakMatchScore; }));
  if (by_score.size() > 5) by_score.resize(5);
  result.weakest_matches = by_score;
  result.d2d_rejected = d2d_rejected_;
  result.hypothesis_counts = odometry_.counts();
  result.odometry_ms_total = odometry_ms_;
  result.graph_ms_total = graph_ms_;
  return result;
}

MappingResult run_mapping(const ScanSource& source, const MappingOptions& options,
                          const std::function<void(std::size_t, std::size_t)>& progress) {
  OfflineMapper mapper(options);
  const std::size_t n = source.size();
  for (std::size_t i = 0; i < n; ++i) {
    mapper.add(source.read(i));
    if (progress) progress(i + 1, n);
  }
  return mapper.finish();
}

}  // namespace semmap::mapping
