#pragma once
// Clustering of frame hypotheses T_a_b (robot b's map frame in robot a's), one per accepted
// keyframe-pair registration: T_mapA_Ai * T_Ai_Bj * inv(T_mapB_Bj). Warehouses repeat (racks every
// bay, aisles alike), so one registration can be slid by a bay or an aisle; the right frame is the
// one that many registrations at distinct places agree on. Frames are level (z up in both maps, as
// lidar odometry on ground robots gives): a hypothesis is a yaw and a 3D translation.

#include <cstddef>
#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "semmap/core/options.hpp"

namespace semmap::fleet_align {

struct FrameHypothesis {
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();
  Eigen::Vector3d place_m = Eigen::Vector3d::Zero();  // where it was seen (robot b's keyframe, its own map frame)
};

struct ClusterOptions {
  // m: below half the shortest bay pitch (1.8 m), so a match slid by one bay falls outside.
  double translation_tolerance_m = 0.8;
  double yaw_tolerance_rad = 0.035;  // rad (2 deg); 2 deg at 30 m is 1 m, so the translation test still bites
  // m: members closer than this to an already counted one are the same place (keyframes ~1 m apart
  // see the same racks, so they would all be slid the same way).
  double min_place_separation_m = 5.0;
  std::optional<OptionError> Validate() const;
};

struct HypothesisCluster {
  std::vector<std::size_t> members;  // indices into the hypotheses
  std::size_t distinct_places = 0;
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // mean yaw and translation of the members
};

// Greedy: the hypothesis supported by the most distinct places (within both tolerances) seeds a
// cluster of everything within tolerance of it; its members are removed and the next is sought.
// Clusters come sorted by distinct places, then members, descending.
std::vector<HypothesisCluster> cluster_hypotheses(const std::vector<FrameHypothesis>& hypotheses,
                                                  const ClusterOptions& options);

// The strongest cluster after clusters[0] that is another frame: one within twice the tolerances of
// clusters[0] is the same frame split by map drift, no rival. nullptr when there is none.
const HypothesisCluster* rival_cluster(const std::vector<HypothesisCluster>& clusters, const ClusterOptions& options);

double yaw_of(const Eigen::Isometry3d& T);
// The level part of T: its yaw about z and its translation.
Eigen::Isometry3d levelled(const Eigen::Isometry3d& T);

}  // namespace semmap::fleet_align
