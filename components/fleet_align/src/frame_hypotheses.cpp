#include "semmap/fleet_align/frame_hypotheses.hpp"

#include <algorithm>
#include <cmath>

namespace semmap::fleet_align {

std::optional<OptionError> ClusterOptions::Validate() const {
  if (auto e = require_positive("translation_tolerance_m", translation_tolerance_m)) return e;
  if (auto e = require_in_range("yaw_tolerance_rad", yaw_tolerance_rad, 1e-6, M_PI)) return e;
  if (auto e = require_non_negative("min_place_separation_m", min_place_separation_m)) return e;
  return std::nullopt;
}

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

Eigen::Isometry3d levelled(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = Eigen::AngleAxisd(yaw_of(T), Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.translation() = T.translation();
  return out;
}

namespace {

bool agree(const FrameHypothesis& x, const FrameHypothesis& y, const ClusterOptions& o) {
  const double dyaw = std::abs(std::remainder(yaw_of(x.T_a_b) - yaw_of(y.T_a_b), 2.0 * M_PI));
  return dyaw <= o.yaw_tolerance_rad && (x.T_a_b.translation() - y.T_a_b.translation()).norm() <= o.translation_tolerance_m;
}

std::size_t distinct_places(const std::vector<FrameHypothesis>& hypotheses, const std::vector<std::size_t>& members,
                            double separation_m) {
  std::vector<Eigen::Vector3d> counted;
  for (std::size_t m : members) {
    const Eigen::Vector3d& p = hypotheses[m].place_m;
    const bool near = std::any_of(counted.begin(), counted.end(),
                                  [&](const Eigen::Vector3d& q) { return (p - q).norm() < separation_m; });
    if (!near) counted.push_back(p);
  }
  return counted.size();
}

}  // namespace

std::vector<HypothesisCluster> cluster_hypotheses(const std::vector<FrameHypothesis>& hypotheses,
                                                  const ClusterOptions& options) {
  std::vector<std::size_t> remaining(hypotheses.size());
  for (std::size_t i = 0; i < remaining.size(); ++i) remaining[i] = i;
  std::vector<HypothesisCluster> clusters;
  while (!remaining.empty()) {
    HypothesisCluster best;
    for (std::size_t seed : remaining) {
      HypothesisCluster c;
      for (std::size_t m : remaining) {
        if (agree(hypotheses[seed], hypotheses[m], options)) c.members.push_back(m);
      }
      c.distinct_places = distinct_places(hypotheses, c.members, options.min_place_separation_m);
      if (c.distinct_places > best.distinct_places ||
          (c.distinct_places == best.distinct_places && c.members.size() > best.members.size())) {
        best = std::move(c);
      }
    }
    // Mean of the members: yaw by its circular mean, translation by the arithmetic mean.
    double s = 0.0, c = 0.0;
    Eigen::Vector3d t = Eigen::Vector3d::Zero();
    for (std::size_t m : best.members) {
      s += std::sin(yaw_of(hypotheses[m].T_a_b));
      c += std::cos(yaw_of(hypotheses[m].T_a_b));
      t += hypotheses[m].T_a_b.translation();
    }
    best.T_a_b.linear() = Eigen::AngleAxisd(std::atan2(s, c), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    best.T_a_b.translation() = t / static_cast<double>(best.members.size());
    std::vector<std::size_t> rest;
    for (std::size_t m : remaining) {
      if (std::find(best.members.begin(), best.members.end(), m) == best.members.end()) rest.push_back(m);
    }
    remaining = std::move(rest);
    clusters.push_back(std::move(best));
  }
  std::stable_sort(clusters.begin(), clusters.end(), [](const HypothesisCluster& x, const HypothesisCluster& y) {
    return x.distinct_places != y.distinct_places ? x.distinct_places > y.distinct_places
                                                  : x.members.size() > y.members.size();
  });
  return clusters;
}

const HypothesisCluster* rival_cluster(const std::vector<HypothesisCluster>& clusters, const ClusterOptions& options) {
  for (std::size_t c = 1; c < clusters.size(); ++c) {
    const Eigen::Isometry3d d = clusters.front().T_a_b.inverse() * clusters[c].T_a_b;
    const bool same_frame = d.translation().norm() <= 2.0 * options.translation_tolerance_m &&
                            std::abs(yaw_of(d)) <= 2.0 * options.yaw_tolerance_rad;
    if (!same_frame) return &clusters[c];
  }
  return nullptr;
}

}  // namespace semmap::fleet_align
