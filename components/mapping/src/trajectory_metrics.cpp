#include "semmap/mapping/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

#include "semmap/mapping/stamp_facts.hpp"

namespace semmap::mapping {
namespace {

ErrorStats stats_of(std::vector<double> values) {
  ErrorStats s;
  s.count = values.size();
  if (values.empty()) return s;
  double sum = 0, sum2 = 0;
  for (double v : values) {
    sum += v;
    sum2 += v * v;
    s.max = std::max(s.max, v);
  }
  s.mean = sum / static_cast<double>(values.size());
  s.rmse = std::sqrt(sum2 / static_cast<double>(values.size()));
  const auto middle = values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2);
  std::nth_element(values.begin(), middle, values.end());
  s.median = *middle;
  if (values.size() % 2 == 0) s.median = 0.5 * (s.median + *std::max_element(values.begin(), middle));
  return s;
}

std::string milliseconds(std::int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g ms", static_cast<double>(ns) * 1e-6);
  return text;
}

std::string seconds(std::int64_t ns) {
  char text[32];
  std::snprintf(text, sizeof(text), "%.9g s", static_cast<double>(ns) * 1e-9);
  return text;
}

Eigen::Vector3d position(const Trajectory& t, std::size_t i) { return t[i].T_frame_body.translation(); }

}  // namespace

PosePairs associate(const Trajectory& estimate, const Trajectory& reference, std::int64_t tolerance_ns) {
  PosePairs pairs;
  std::vector<std::size_t> order(reference.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return reference[a].stamp_ns < reference[b].stamp_ns; });
  for (std::size_t i = 0; i < estimate.size(); ++i) {
    const std::int64_t t = estimate[i].stamp_ns;
    auto it = std::lower_bound(order.begin(), order.end(), t,
                               [&](std::size_t r, std::int64_t value) { return reference[r].stamp_ns < value; });
    std::size_t best = reference.size();
    std::int64_t best_dt = tolerance_ns + 1;
    for (auto candidate : {it, it == order.begin() ? it : it - 1}) {
      if (candidate == order.end()) continue;
      const std::int64_t dt = std::llabs(reference[*candidate].stamp_ns - t);
      if (dt < best_dt) {
        best_dt = dt;
        best = *candidate;
      }
    }
    if (best < reference.size() && best_dt <= tolerance_ns) pairs.emplace_back(i, best);
  }
  return pairs;
}

std::optional<std::string> stamp_problem(const Trajectory& trajectory) {
  const std::size_t n = trajectory.size();
  if (n < 2) return std::nullopt;
  std::vector<std::int64_t> stamps(n);
  for (std::size_t i = 0; i < n; ++i) stamps[i] = trajectory[i].stamp_ns;
  const StampFacts f = stamp_facts(stamps);
  if (f.all_zero) return "all " + std::to_string(n) + " stamps are 0";
  if (f.distinct < n) return std::to_string(f.distinct) + " distinct stamps for " + std::to_string(n) + " poses";
  if (f.backwards > 0) {
    const std::size_t i = f.first_backwards;
    return "the stamps decrease at pose " + std::to_string(i + 1) + " of " + std::to_string(n) + " (" +
           seconds(trajectory[i].stamp_ns) + " after " + seconds(trajectory[i - 1].stamp_ns) + ")";
  }
  return std::nullopt;
}

PoseMatch match_poses(const Trajectory& estimate, const Trajectory& reference, PoseMatching matching,
                      std::int64_t tolerance_ns) {
  const std::string counts = std::to_string(estimate.size()) + " estimate and " + std::to_string(reference.size()) +
                             " reference poses";
  PoseMatch out;
  std::string why;  // kAuto: what decided it
  if (matching == PoseMatching::kAuto) {
    const auto estimate_problem = stamp_problem(estimate);
    const auto reference_problem = stamp_problem(reference);
    std::string problem;
    if (estimate_problem && reference_problem) {
      problem = "the stamps of both cannot be trusted (" +
                (*estimate_problem == *reference_problem
                     ? *estimate_problem + " in each"
                     : "estimate: " + *estimate_problem + "; reference: " + *reference_problem) +
                ")";
    } else if (estimate_problem) {
      problem = "the estimate's stamps cannot be trusted (" + *estimate_problem + ")";
    } else if (reference_problem) {
      problem = "the reference's stamps cannot be trusted (" + *reference_problem + ")";
    }
    if (!problem.empty() && estimate.size() == reference.size()) {
      matching = PoseMatching::kOrder;
      why = problem + " and both have " + std::to_string(estimate.size()) + " poses";
    } else {
      matching = PoseMatching::kStamp;
      why = problem.empty() ? "the stamps increase strictly"
                            : problem + " but the counts differ (" + counts + "), so pose i is not pose i";
    }
  } else {
    why = "asked";
  }
  if (matching == PoseMatching::kOrder) {
    if (estimate.size() != reference.size()) {
      throw std::invalid_argument("matching by order needs as many estimate as reference poses (" + counts + ")");
    }
    out.used = PoseMatching::kOrder;
    for (std::size_t i = 0; i < estimate.size(); ++i) out.pairs.emplace_back(i, i);
    out.reason = "by order (pose i with pose i, " + std::to_string(out.pairs.size()) + " pairs): " + why;
    return out;
  }
  out.used = PoseMatching::kStamp;
  out.pairs = associate(estimate, reference, tolerance_ns);
  out.reason = "by stamp (nearest within " + milliseconds(tolerance_ns) + ", " + std::to_string(out.pairs.size()) +
               " of " + std::to_string(estimate.size()) + " estimate poses matched): " + why;
  return out;
}

bool is_planar(const Trajectory& trajectory) {
  if (trajectory.empty()) return true;
  const double z0 = trajectory.front().T_frame_body.translation().z();
  return std::all_of(trajectory.begin(), trajectory.end(), [z0](const PoseStamped& p) {
    const Eigen::Matrix3d& R = p.T_frame_body.linear();
    // The body's z axis (third column) stays the world's: its x and y components are the tilt.
    return std::abs(p.T_frame_body.translation().z() - z0) <= 1e-6 && std::hypot(R(0, 2), R(1, 2)) <= 1e-6;
  });
}

Eigen::Isometry3d planar_alignment(const Trajectory& estimate, const Trajectory& reference, const PosePairs& pairs) {
  if (pairs.size() < 2) {
    throw std::invalid_argument("planar alignment needs at least 2 poses with matching stamps (found " +
                                std::to_string(pairs.size()) + ")");
  }
  Eigen::Vector3d mean_est = Eigen::Vector3d::Zero(), mean_ref = Eigen::Vector3d::Zero();
  for (const auto& [e, r] : pairs) {
    mean_est += position(estimate, e);
    mean_ref += position(reference, r);
  }
  mean_est /= static_cast<double>(pairs.size());
  mean_ref /= static_cast<double>(pairs.size());
  double sin_sum = 0.0, cos_sum = 0.0;  // the 2D Procrustes rotation from the centred positions
  for (const auto& [e, r] : pairs) {
    const Eigen::Vector3d a = position(estimate, e) - mean_est;
    const Eigen::Vector3d b = position(reference, r) - mean_ref;
    sin_sum += a.x() * b.y() - a.y() * b.x();
    cos_sum += a.x() * b.x() + a.y() * b.y();
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(sin_sum, cos_sum), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = mean_ref - T.linear() * mean_est;
  return T;
}

Eigen::Isometry3d planar_alignment(const Trajectory& estimate, const Trajectory& reference, std::int64_t tolerance_ns) {
  return planar_alignment(estimate, reference, associate(estimate, reference, tolerance_ns));
}

AbsoluteError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                        const PosePairs& pairs, TrajectoryAlignment alignment) {
  if (alignment == TrajectoryAlignment::kAuto) {
    alignment = is_planar(estimate) && is_planar(reference) ? TrajectoryAlignment::kSE2 : TrajectoryAlignment::kSE3;
  }
  const bool se2 = alignment == TrajectoryAlignment::kSE2;
  const std::size_t needed = se2 ? 2 : 3;
  if (pairs.size() < needed) {
    throw std::invalid_argument(std::string("ATE with ") + (se2 ? "SE(2)" : "SE(3)") + " alignment needs at least " +
                                std::to_string(needed) + " matched poses (found " + std::to_string(pairs.size()) + ")");
  }
  AbsoluteError out;
  if (se2) {
    out.T_reference_estimate = planar_alignment(estimate, reference, pairs);
  } else {
    Eigen::Matrix3Xd est(3, static_cast<Eigen::Index>(pairs.size())), ref(3, static_cast<Eigen::Index>(pairs.size()));
    for (std::size_t k = 0; k < pairs.size(); ++k) {
      est.col(static_cast<Eigen::Index>(k)) = position(estimate, pairs[k].first);
      ref.col(static_cast<Eigen::Index>(k)) = position(reference, pairs[k].second);
    }
    out.T_reference_estimate.matrix() = Eigen::umeyama(est, ref, false);
  }
  std::vector<double> errors;
  errors.reserve(pairs.size());
  for (const auto& [e, r] : pairs) {
    errors.push_back((out.T_reference_estimate * position(estimate, e) - position(reference, r)).norm());
  }
  out.translation_m = stats_of(std::move(errors));
  return out;
}

AbsoluteError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                        std::int64_t tolerance_ns) {
  const PosePairs pairs = associate(estimate, reference, tolerance_ns);
  if (pairs.size() < 3) {
    throw std::invalid_argument("ATE needs at least 3 poses with matching stamps (found " + std::to_string(pairs.size()) + ")");
  }
  return absolute_trajectory_error(estimate, reference, pairs, TrajectoryAlignment::kSE3);
}

RelativeError relative_pose_error(const Trajectory& estimate, const Trajectory& reference, const PosePairs& pairs,
                                  double delta_m) {
  std::vector<double> path(pairs.size(), 0.0);  // reference path length at each associated pose
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    path[k] = path[k - 1] + (position(reference, pairs[k].second) - position(reference, pairs[k - 1].second)).norm();
  }
  std::vector<double> translation, rotation;
  std::size_t j = 0;
  for (std::size_t i = 0; i + 1 < pairs.size(); ++i) {
    if (delta_m <= 0) {
      j = i + 1;
    } else {
      j = std::max(j, i + 1);
      while (j < pairs.size() && path[j] - path[i] < delta_m) ++j;
      if (j >= pairs.size()) break;
    }
    const Eigen::Isometry3d dref = reference[pairs[i].second].T_frame_body.inverse() * reference[pairs[j].second].T_frame_body;
    const Eigen::Isometry3d dest = estimate[pairs[i].first].T_frame_body.inverse() * estimate[pairs[j].first].T_frame_body;
    const Eigen::Isometry3d e = dref.inverse() * dest;
    translation.push_back(e.translation().norm());
    rotation.push_back(Eigen::AngleAxisd(e.linear()).angle() * 180.0 / M_PI);
  }
  return {stats_of(std::move(translation)), stats_of(std::move(rotation))};
}

RelativeError relative_pose_error(const Trajectory& estimate, const Trajectory& reference, double delta_m,
                                  std::int64_t tolerance_ns) {
  return relative_pose_error(estimate, reference, associate(estimate, reference, tolerance_ns), delta_m);
}

std::optional<OptionError> TrajectoryEvaluationOptions::Validate() const {
  if (auto e = require_non_negative("stamp_tolerance_ns", stamp_tolerance_ns)) return e;
  if (!std::isfinite(rpe_delta_m)) return OptionError{"rpe_delta_m", "must be a finite number of metres"};
  if (auto e = require_positive("rpe_delta_m", rpe_delta_m)) return e;
  return std::nullopt;
}

TrajectoryEvaluation evaluate_trajectory(const Trajectory& estimate, const Trajectory& reference,
                                         const TrajectoryEvaluationOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument(e->field + ": " + e->rule);
  TrajectoryEvaluation out;
  out.estimate_poses = estimate.size();
  out.reference_poses = reference.size();
  out.match = match_poses(estimate, reference, options.matching, options.stamp_tolerance_ns);

  out.alignment = options.alignment;
  if (options.alignment != TrajectoryAlignment::kAuto) {
    out.alignment_reason = "asked";
  } else {
    const bool estimate_planar = is_planar(estimate), reference_planar = is_planar(reference);
    out.alignment = estimate_planar && reference_planar ? TrajectoryAlignment::kSE2 : TrajectoryAlignment::kSE3;
    out.alignment_reason = estimate_planar && reference_planar ? "both trajectories are planar"
                           : !estimate_planar                  ? "the estimate is not planar (its height or tilt varies)"
                                                               : "the reference is not planar (its height or tilt varies)";
  }
  out.ate = absolute_trajectory_error(estimate, reference, out.match.pairs, out.alignment);
  out.rpe_consecutive = relative_pose_error(estimate, reference, out.match.pairs, 0.0);
  out.rpe_delta = relative_pose_error(estimate, reference, out.match.pairs, options.rpe_delta_m);
  return out;
}

}  // namespace semmap::mapping
