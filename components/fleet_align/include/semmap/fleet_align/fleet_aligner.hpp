#pragma once
// Inter-robot alignment for robots that do not start in a common frame (issue 10): robot b's
// keyframes are matched to robot a's (the reference, whose map frame is the fleet frame):
//  1. candidates: for every keyframe_stride-th keyframe of b, the nearest_candidates keyframes of a
//     by NDT-histogram distance (components/places: rotation invariant by the dominant wall direction);
//  2. each pair is registered with D2D-NDT from the yaw hypotheses the two dominant directions give
//     (modulo yaw_hypothesis_step_deg) and accepted, as the pose graph accepts loops, when it
//     converged and the clouds overlap by min_overlap;
//  3. every accepted pair gives a frame hypothesis T_a_b; they are clustered (frame_hypotheses.hpp)
//     and the frame is accepted only when min_consistent_matches distinct places agree and no
//     other cluster comes close (max_ambiguity_ratio);
//  4. both pose graphs plus the consistent inter-robot edges are optimised jointly (joint_graph.hpp).
// Nothing is logged; the outcome says what happened and why.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/g2o.hpp"
#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/fleet_align/frame_hypotheses.hpp"
#include "semmap/fleet_align/joint_graph.hpp"
#include "semmap/places/ndt_histogram.hpp"
#include "semmap/pose_graph/pose_graph_optimizer.hpp"
#include "semmap/registration/d2d_registration.hpp"

namespace semmap::fleet_align {

struct FleetAlignOptions {
  places::NdtHistogramOptions descriptor;  // the places component's defaults
  int keyframe_stride = 3;         // every n-th keyframe of the robot being aligned is matched (count)
  int nearest_candidates = 3;      // reference keyframes per keyframe, by descriptor distance (count)
  int max_registrations = 400;     // pair registrations per align() call, best descriptor distances first
  int min_keyframes = 3;           // per robot, before matching is tried (count)
  // deg: the dominant wall direction is known modulo 180 deg and in a hall of right angles the
  // rack and the wall directions swap; 90 tries 4 yaws per pair, 180 tries 2.
  double yaw_hypothesis_step_deg = 90.0;
  RegistrationOptions registration = [] {
    RegistrationOptions r;
    r.resolutions_m = {4.0, 2.0, 1.0, 0.5};  // the loop-closure levels: the guess is off by metres
    return r;
  }();
  // Overlap after registration (fraction of b's voxels on a's): above the pose graph's 0.3, which
  // a neighbouring aisle passes, because no correction check backs it up. It depends on the scans'
  // density: on coop_like at 0.4 deg azimuth (fleet_align_bench, 250 s) pairs in the true frame
  // reach 0.53-0.96 (mean 0.81), pairs slid by aisles or bays 0.50-0.84 (mean 0.61), and 0.7 sorts
  // them far better; but on 1 deg scans (the unit tests) right pairs stay below 0.7. So 0.5, with
  // the ambiguity test as the guard; dense scans may raise it (docs/methods/fleet_align.md).
  double min_overlap = 0.5;
  double overlap_voxel_m = 0.5;               // m, voxel of that test (the pose graph's)
  ClusterOptions cluster;
  int min_consistent_matches = 3;             // distinct places that must agree on T_a_b (count)
  // The runner-up cluster's distinct places must be below this share of the best's (unitless):
  // two frames almost equally supported means the hall repeats and neither is trusted. Clusters
  // within twice the cluster tolerances of the best are the same frame split by drift, no rival.
  double max_ambiguity_ratio = 0.5;
  double sigma_min_translation_m = 0.05;      // m, floors on inter-robot edges (the loop closures')
  double sigma_min_rotation_rad = 0.005;      // rad
  // Used for a robot without its own pose graph: a chain of odometry edges of these sigmas.
  double chain_sigma_translation_m = 0.05;    // m
  double chain_sigma_rotation_rad = 0.005;    // rad
  // SE(2): graphs when no robot graph is given, and planar registration (z, roll, pitch kept).
  bool planar = false;
  // With a prior frame (a restarted robot, first looked for where it was last seen): the reference
  // keyframes within this distance of each keyframe's place under the prior are its candidates (m).
  double prior_search_radius_m = 15.0;
  // Near a prior, the reference keyframes per keyframe, nearest first (count): only the session's
  // first few keyframes overlap the reference, so each is tried against more of it.
  int prior_nearest_candidates = 6;
  // Near the prior, the frame is accepted when pairs of this many distinct keyframes of the robot
  // agree (count), no rival frame is
  // supported nearly as well (max_ambiguity_ratio, on matches) and the frame is within these
  // offsets of the prior. A restarted robot stops where its pipeline died, so its new session
  // starts within about a keyframe spacing of its last pose (the rejoin test: 0.08-1.44 m). On
  // coop_like (session_aligner_test) priors -1.5..+2 m off along the route aligned to 0.06 m;
  // at -2 and -3 m a frame slid by a bay was the strongest and was refused only as ambiguous, so
  // the registration's basin, not this bound, is what limits how wrong a prior may be.
  int prior_min_consistent_matches = 2;
  double prior_max_offset_m = 2.5;    // m
  double prior_max_offset_deg = 10.0; // deg
  pose_graph::OptimizerOptions optimizer = [] {
    pose_graph::OptimizerOptions o;
    o.init = pose_graph::OptimizerOptions::Init::kAsGiven;  // b from the cluster's T_a_b
    o.robust_loss = true;   // Huber on loops and inter-robot edges
    o.huber_delta = 1.0;
    o.refine_se_sync = false;
    o.max_iterations = 50;
    return o;
  }();

  std::optional<OptionError> Validate() const;
};

struct AlignmentKeyframe {
  std::uint64_t id = 0;
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();  // in the robot's own map frame
  PointCloud cloud;  // sensor frame (a keyframe cloud: range-cropped, voxel-filtered)
};

enum class AlignmentStatus {
  kAligned,
  kTooFewKeyframes,     // a robot has fewer than min_keyframes
  kNoAcceptedMatch,     // no pair registration passed
  kTooFewConsistent,    // the best cluster has fewer than min_consistent_matches distinct places
  kAmbiguous,           // a second frame is supported almost as well
  kFarFromPrior,        // near a prior: the frame the pairs agree on is not near it
  kCancelled,           // the caller asked to stop
};
const char* to_string(AlignmentStatus status);

// One keyframe-pair registration, accepted or not.
struct PairRegistration {
  std::size_t keyframe_a = 0, keyframe_b = 0;  // indices in each robot's keyframes
  double descriptor_distance = 0.0;
  double initial_yaw_rad = 0.0;  // the yaw hypothesis that won
  bool converged = false;
  bool accepted = false;
  bool consistent = false;       // member of the accepted cluster
  double overlap = 0.0;
  double score = 0.0;
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();  // T_Ai_Bj
  Covariance6 covariance = Covariance6::Zero();
  std::string reason;            // "accepted", or why not
};

// One frame cluster, as the report lists the strongest.
struct ClusterSummary {
  Eigen::Isometry3d T_a_b = Eigen::Isometry3d::Identity();
  std::size_t matches = 0;
  std::size_t places = 0;
};

struct AlignmentReport {
  AlignmentStatus status = AlignmentStatus::kTooFewKeyframes;
  std::string reason;                 // a sentence with the counts
  std::size_t keyframes_a = 0, keyframes_b = 0;
  std::size_t registrations = 0;      // pairs registered
  std::size_t accepted = 0;           // pairs accepted
  std::size_t clusters = 0;
  std::size_t best_cluster_matches = 0;
  std::size_t best_cluster_places = 0;
  std::size_t runner_up_places = 0;   // of the strongest cluster that is another frame
  std::vector<ClusterSummary> strongest_clusters;  // up to 5, strongest first
  std::vector<PairRegistration> pairs;
  double match_ms = 0.0;              // descriptors, registrations, clustering
  double optimize_ms = 0.0;
  std::string optimizer_message;
};

struct Alignment {
  Eigen::Isometry3d T_fleet_robot = Eigen::Isometry3d::Identity();  // after the joint optimisation
  Eigen::Isometry3d T_fleet_robot_cluster = Eigen::Isometry3d::Identity();  // the cluster's, before it
  std::vector<Eigen::Isometry3d> T_fleet_keyframes_reference;  // the reference's keyframes, jointly optimised
  std::vector<Eigen::Isometry3d> T_fleet_keyframes_robot;      // the robot's keyframes in the fleet frame
  std::size_t inter_robot_edges = 0;
};

struct AlignmentOutcome {
  std::optional<Alignment> alignment;  // set when report.status is kAligned
  AlignmentReport report;
};

class FleetAligner {
 public:
  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit FleetAligner(const FleetAlignOptions& options);

  // Keyframes of one robot in order; the descriptor is computed here. Throws std::invalid_argument
  // for an empty robot id or an id that does not increase.
  void add_keyframe(const std::string& robot_id, AlignmentKeyframe keyframe);
  // The same with its descriptor computed earlier (places::ndt_histogram with options().descriptor).
  void add_keyframe(const std::string& robot_id, AlignmentKeyframe keyframe, places::NdtHistogram descriptor);
  // The robot's own pose graph (odometry edges and own loops): vertex k is its k-th keyframe, the
  // vertex estimates replace the keyframes' poses. Without one a chain of odometry edges is used.
  // Throws std::invalid_argument when the vertex count differs from the keyframes added.
  void set_pose_graph(const std::string& robot_id, PoseGraph graph);

  std::size_t keyframes(const std::string& robot_id) const;
  const FleetAlignOptions& options() const { return options_; }

  // Robot `robot_id` in the frame of `reference_id` (the fleet frame). Throws std::invalid_argument
  // for an unknown robot or a robot aligned to itself. With prior_T_a_b the candidates are the
  // reference keyframes near each keyframe's place under the prior, each registered once from the
  // prior's relative pose (no descriptor, no yaw hypotheses); the checks after are the same.
  // `cancelled`, when given, is asked before each pair registration: true ends the call with
  // status kCancelled.
  AlignmentOutcome align(const std::string& reference_id, const std::string& robot_id,
                         const std::optional<Eigen::Isometry3d>& prior_T_a_b = std::nullopt,
                         const std::function<bool()>& cancelled = {}) const;

 private:
  struct StoredKeyframe {
    AlignmentKeyframe keyframe;
    places::NdtHistogram descriptor;
  };
  struct Robot {
    std::vector<StoredKeyframe> keyframes;
    std::optional<PoseGraph> graph;
  };
  PoseGraph graph_of(const Robot& robot) const;

  FleetAlignOptions options_;
  std::map<std::string, Robot> robots_;
};

}  // namespace semmap::fleet_align
