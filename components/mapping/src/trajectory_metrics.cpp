#include "semmap/mapping/trajectory_metrics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <vector>

#include <Eigen/Geometry>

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
  std::nth_element(values.begin(), values.begin() + static_cast<std::ptrdiff_t>(values.size() / 2), values.end());
  s.median = values[values.size() / 2];
  return s;
}

}  // namespace

std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& estimate, const Trajectory& reference,
                                                           std::int64_t tolerance_ns) {
  std::vector<std::pair<std::size_t, std::size_t>> pairs;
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

AbsoluteError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                        std::int64_t tolerance_ns) {
  const auto pairs = associate(estimate, reference, tolerance_ns);
  if (pairs.size() < 3) {
    throw std::invalid_argument("ATE needs at least 3 poses with matching stamps (found " + std::to_string(pairs.size()) + ")");
  }
  Eigen::Matrix3Xd est(3, static_cast<Eigen::Index>(pairs.size())), ref(3, static_cast<Eigen::Index>(pairs.size()));
  for (std::size_t k = 0; k < pairs.size(); ++k) {
    est.col(static_cast<Eigen::Index>(k)) = estimate[pairs[k].first].T_frame_body.translation();
    ref.col(static_cast<Eigen::Index>(k)) = reference[pairs[k].second].T_frame_body.translation();
  }
  AbsoluteError out;
  out.T_reference_estimate.matrix() = Eigen::umeyama(est, ref, false);
  std::vector<double> errors;
  for (Eigen::Index k = 0; k < est.cols(); ++k) errors.push_back((out.T_reference_estimate * Eigen::Vector3d(est.col(k)) - ref.col(k)).norm());
  out.translation_m = stats_of(std::move(errors));
  return out;
}

Eigen::Isometry3d planar_alignment(const Trajectory& estimate, const Trajectory& reference, std::int64_t tolerance_ns) {
  const auto pairs = associate(estimate, reference, tolerance_ns);
  if (pairs.size() < 2) {
    throw std::invalid_argument("planar alignment needs at least 2 poses with matching stamps (found " +
                                std::to_string(pairs.size()) + ")");
  }
  Eigen::Vector3d mean_est = Eigen::Vector3d::Zero(), mean_ref = Eigen::Vector3d::Zero();
  for (const auto& [e, r] : pairs) {
    mean_est += estimate[e].T_frame_body.translation();
    mean_ref += reference[r].T_frame_body.translation();
  }
  mean_est /= static_cast<double>(pairs.size());
  mean_ref /= static_cast<double>(pairs.size());
  double sin_sum = 0.0, cos_sum = 0.0;  // the 2D Procrustes rotation from the centred positions
  for (const auto& [e, r] : pairs) {
    const Eigen::Vector3d a = estimate[e].T_frame_body.translation() - mean_est;
    const Eigen::Vector3d b = reference[r].T_frame_body.translation() - mean_ref;
    sin_sum += a.x() * b.y() - a.y() * b.x();
    cos_sum += a.x() * b.x() + a.y() * b.y();
  }
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(std::atan2(sin_sum, cos_sum), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = mean_ref - T.linear() * mean_est;
  return T;
}

RelativeError relative_pose_error(const Trajectory& estimate, const Trajectory& reference, double delta_m,
                                  std::int64_t tolerance_ns) {
  const auto pairs = associate(estimate, reference, tolerance_ns);
  std::vector<double> path(pairs.size(), 0.0);  // reference path length at each associated pose
  for (std::size_t k = 1; k < pairs.size(); ++k) {
    path[k] = path[k - 1] + (reference[pairs[k].second].T_frame_body.translation() -
                             reference[pairs[k - 1].second].T_frame_body.translation()).norm();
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

}  // namespace semmap::mapping
