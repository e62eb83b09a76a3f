#include "semmap/odometry/multi_hypothesis_odometry.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semmap::odometry {
namespace {

const LidarOdometryOptions& validated(const LidarOdometryOptions& odometry, const MultiHypothesisOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("odometry hypotheses: " + e->field + ": " + e->rule);
  return odometry;
}

double yaw_rad(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

}  // namespace

std::optional<OptionError> MultiHypothesisOptions::Validate() const {
  if (auto e = require_in_range("max_hypotheses", max_hypotheses, 1, 64)) return e;
  if (auto e = candidates.Validate()) {
    e->field = "candidates." + e->field;
    return e;
  }
  if (auto e = require_non_negative("branch_margin", branch_margin)) return e;
  if (auto e = require_positive("prune_margin", prune_margin)) return e;
  if (auto e = require_in_range("decision_lag_scans", decision_lag_scans, 1, 10000)) return e;
  if (auto e = require_non_negative("merge_distance_m", merge_distance_m)) return e;
  if (auto e = require_non_negative("merge_angle_rad", merge_angle_rad)) return e;
  return std::nullopt;
}

std::string MultiHypothesisCounts::summary() const {
  return std::to_string(branches) + " branches, " + std::to_string(overturned) + " greedy choices overturned, " +
         std::to_string(decided_by_lag) + " decided after the lag, at most " + std::to_string(most_hypotheses) +
         " hypotheses at once";
}

MultiHypothesisOdometry::MultiHypothesisOdometry(const LidarOdometryOptions& odometry, const MultiHypothesisOptions& options)
    : options_(options), branches_{Branch{LidarOdometry(validated(odometry, options)), 0.0, {}}} {
  options_.candidates.max_objective_gap = options_.branch_margin;  // no other answer could branch
}

std::size_t MultiHypothesisOdometry::keyframe_count() const { return branches_.front().odometry.keyframe_count(); }

std::vector<MultiHypothesisOdometry::Branch> MultiHypothesisOdometry::expand(
    const PointCloud& scan_sensor, const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) {
  const std::size_t scan_index = next_scan_++;
  std::vector<Branch> children;
  for (Branch& branch : branches_) {
    std::vector<CorrelativeResult> answers;
    if (options_.max_hypotheses > 1 && !wheel_T_odom_sensor) answers = branch.odometry.candidates(scan_sensor, options_.candidates);
    // Second answers first, from copies of the branch before it takes the scan.
    for (std::size_t k = 1; k < answers.size(); ++k) {
      if (answers[k].objective < answers.front().objective - options_.branch_margin) continue;
      Branch child = branch;
      OdometryStep step = child.odometry.process_from(scan_sensor, answers[k]);
      child.objective += answers[k].objective;
      child.pending.push_back({next_id_++, false, {scan_index, std::move(step)}});
      children.push_back(std::move(child));
      ++counts_.branches;
    }
    OdometryStep step = answers.empty() ? branch.odometry.process(scan_sensor, wheel_T_odom_sensor)
                                        : branch.odometry.process_from(scan_sensor, answers.front());
    if (!answers.empty()) branch.objective += answers.front().objective;
    branch.pending.push_back({next_id_++, true, {scan_index, std::move(step)}});
    children.push_back(std::move(branch));
  }
  return children;
}

void MultiHypothesisOdometry::keep_best(std::vector<Branch>& children) {
  std::stable_sort(children.begin(), children.end(), [](const Branch& a, const Branch& b) { return a.objective > b.objective; });
  std::vector<Branch> kept;
  const double best = children.front().objective;
  for (Branch& child : children) {
    if (static_cast<int>(kept.size()) == options_.max_hypotheses) break;
    if (child.objective < best - options_.prune_margin) break;
    const Eigen::Isometry3d& T = child.pending.back().decided.step.T_odom_sensor;
    const bool same_as_better = std::any_of(kept.begin(), kept.end(), [&](const Branch& k) {
      const Eigen::Isometry3d d = k.pending.back().decided.step.T_odom_sensor.inverse() * T;
      return d.translation().norm() < options_.merge_distance_m && std::abs(yaw_rad(d)) < options_.merge_angle_rad;
    });
    if (!same_as_better) kept.push_back(std::move(child));
  }
  branches_ = std::move(kept);
  counts_.most_hypotheses = std::max(counts_.most_hypotheses, branches_.size());
}

std::vector<DecidedStep> MultiHypothesisOdometry::decide() {
  std::vector<DecidedStep> decided;
  while (!branches_.front().pending.empty()) {
    const std::uint64_t front = branches_.front().pending.front().id;
    const bool agreed = std::all_of(branches_.begin(), branches_.end(), [&](const Branch& b) {
      return !b.pending.empty() && b.pending.front().id == front;
    });
    if (!agreed) {
      if (static_cast<int>(branches_.front().pending.size()) <= options_.decision_lag_scans) break;
      // Waited long enough: the best branch decides, and the branches that disagree go.
      branches_.erase(std::remove_if(branches_.begin() + 1, branches_.end(),
                                     [&](const Branch& b) { return b.pending.empty() || b.pending.front().id != front; }),
                      branches_.end());
      ++counts_.decided_by_lag;
    }
    Pending& pending = branches_.front().pending.front();
    if (!pending.greedy) ++counts_.overturned;
    decided.push_back(std::move(pending.decided));
    for (Branch& b : branches_) b.pending.pop_front();
  }
  return decided;
}

std::vector<DecidedStep> MultiHypothesisOdometry::process(const PointCloud& scan_sensor,
                                                          const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) {
  std::vector<Branch> children = expand(scan_sensor, wheel_T_odom_sensor);
  keep_best(children);
  latest_ = branches_.front().pending.back().decided.step.T_odom_sensor;
  return decide();
}

std::vector<DecidedStep> MultiHypothesisOdometry::finish() {
  branches_.erase(branches_.begin() + 1, branches_.end());  // the best decides what is left
  return decide();
}

}  // namespace semmap::odometry
