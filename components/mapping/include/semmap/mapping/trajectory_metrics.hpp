#pragma once
// Trajectory accuracy against a reference (Sturm et al., IROS 2012, the TUM RGB-D benchmark's
// definitions): absolute trajectory error after a rigid alignment, and relative pose error.
// docs/methods/mapping.md, "How trajectories are scored", states them as implemented here.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/core/pose.hpp"

namespace semmap::mapping {

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;  // of an even count: the mean of the two middle values
  double max = 0.0;
};

// (estimate index, reference index) of each matched pose, in estimate order.
using PosePairs = std::vector<std::pair<std::size_t, std::size_t>>;

// Pairs estimate[i] with the reference pose of the same stamp (within tolerance_ns, nearest);
// unmatched estimates are skipped. Returns pairs of indices (estimate, reference).
PosePairs associate(const Trajectory& estimate, const Trajectory& reference, std::int64_t tolerance_ns);

// How poses are paired. kOrder: pose i with pose i (one pose per scan on both sides, e.g. semmap
// map's trajectory.tum against the log's FLASER poses). kAuto: kOrder when both have the same
// number of poses and either's stamps cannot be trusted (stamp_problem), else kStamp.
enum class PoseMatching { kAuto, kStamp, kOrder };

// Why a trajectory's stamps cannot pair its poses, or nullopt when they increase strictly. Real
// CARMEN logs have all stamps 0 (orebro) or stamps printed with too few digits to differ (csail:
// 2 distinct stamps for 406 scans).
std::optional<std::string> stamp_problem(const Trajectory& trajectory);

struct PoseMatch {
  PosePairs pairs;
  PoseMatching used = PoseMatching::kStamp;  // kStamp or kOrder, never kAuto
  std::string reason;                         // one line: how and why
};
// Throws std::invalid_argument for kOrder with different pose counts.
PoseMatch match_poses(const Trajectory& estimate, const Trajectory& reference, PoseMatching matching,
                      std::int64_t tolerance_ns);

// Every pose at one height (within 1e-6 m) and turned about z only (tilt within 1e-6 rad): a 2D
// trajectory.
bool is_planar(const Trajectory& trajectory);

// kSE2: a turn about z (yaw) and a shift; kSE3: a rotation and a shift (Horn / Umeyama, no scale).
// kAuto: kSE2 when both trajectories are planar, else kSE3.
enum class TrajectoryAlignment { kAuto, kSE2, kSE3 };

struct AbsoluteError {
  ErrorStats translation_m;
  Eigen::Isometry3d T_reference_estimate = Eigen::Isometry3d::Identity();  // the alignment used
};
// ATE: positions aligned by the least-squares rigid transform (Horn / Umeyama, no scale).
// Throws std::invalid_argument with fewer than 3 associated poses.
AbsoluteError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                        std::int64_t tolerance_ns = 1'000'000);
// ATE over given pairs with the given alignment (kAuto resolved as above). Throws
// std::invalid_argument with fewer than 2 pairs (kSE2) or 3 (kSE3).
AbsoluteError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                        const PosePairs& pairs, TrajectoryAlignment alignment);

// The rigid transform T_reference_estimate that turns about z only (yaw) and shifts, fitted to
// the positions by least squares: for maps whose z axis is already vertical, where a full 3D fit
// over a near-planar route would tilt them. Throws std::invalid_argument with fewer than 2 poses.
Eigen::Isometry3d planar_alignment(const Trajectory& estimate, const Trajectory& reference,
                                   std::int64_t tolerance_ns = 1'000'000);
Eigen::Isometry3d planar_alignment(const Trajectory& estimate, const Trajectory& reference, const PosePairs& pairs);

struct RelativeError {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
};
// RPE over pose pairs (i, j): j is the next associated pose (delta_m = 0) or the first one at least
// delta_m of reference path length after i. Error = (Tref_i^-1 Tref_j)^-1 (Test_i^-1 Test_j).
RelativeError relative_pose_error(const Trajectory& estimate, const Trajectory& reference, double delta_m,
                                  std::int64_t tolerance_ns = 1'000'000);
RelativeError relative_pose_error(const Trajectory& estimate, const Trajectory& reference, const PosePairs& pairs,
                                  double delta_m);

// Everything `semmap eval-trajectory` reports, in one call.
struct TrajectoryEvaluationOptions {
  PoseMatching matching = PoseMatching::kAuto;
  std::int64_t stamp_tolerance_ns = 1'000'000;  // kStamp: nearest reference stamp within this
  TrajectoryAlignment alignment = TrajectoryAlignment::kAuto;
  double rpe_delta_m = 5.0;  // the path-distance RPE (docs/performance.md's 2D laser table)

  std::optional<OptionError> Validate() const;
};

struct TrajectoryEvaluation {
  std::size_t estimate_poses = 0;
  std::size_t reference_poses = 0;
  PoseMatch match;
  TrajectoryAlignment alignment = TrajectoryAlignment::kSE2;  // the one used, never kAuto
  std::string alignment_reason;                              // one line
  AbsoluteError ate;
  RelativeError rpe_consecutive;  // consecutive matched poses
  RelativeError rpe_delta;        // pairs options.rpe_delta_m of reference path apart
};
// Throws std::invalid_argument for invalid options, kOrder with different counts, or too few
// matched poses for the alignment.
TrajectoryEvaluation evaluate_trajectory(const Trajectory& estimate, const Trajectory& reference,
                                         const TrajectoryEvaluationOptions& options = {});

}  // namespace semmap::mapping
