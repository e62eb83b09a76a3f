#pragma once
// Trajectory accuracy against a reference (Sturm et al., IROS 2012, the TUM RGB-D benchmark's
// definitions): absolute trajectory error after a rigid alignment, and relative pose error.

#include <cstddef>

#include "semmap/core/pose.hpp"

namespace semmap::mapping {

struct ErrorStats {
  std::size_t count = 0;
  double rmse = 0.0;
  double mean = 0.0;
  double median = 0.0;
  double max = 0.0;
};

// Pairs estimate[i] with the reference pose of the same stamp (within tolerance_ns, nearest);
// unmatched estimates are skipped. Returns pairs of indices (estimate, reference).
std::vector<std::pair<std::size_t, std::size_t>> associate(const Trajectory& estimate, const Trajectory& reference,
                                                           std::int64_t tolerance_ns);

struct AbsoluteError {
  ErrorStats translation_m;
  Eigen::Isometry3d T_reference_estimate = Eigen::Isometry3d::Identity();  // the alignment used
};
// ATE: positions aligned by the least-squares rigid transform (Horn / Umeyama, no scale).
// Throws std::invalid_argument with fewer than 3 associated poses.
AbsoluteError absolute_trajectory_error(const Trajectory& estimate, const Trajectory& reference,
                                        std::int64_t tolerance_ns = 1'000'000);

// The rigid transform T_reference_estimate that turns about z only (yaw) and shifts, fitted to
// the positions by least squares: for maps whose z axis is already vertical, where a full 3D fit
// over a near-planar route would tilt them. Throws std::invalid_argument with fewer than 2 poses.
Eigen::Isometry3d planar_alignment(const Trajectory& estimate, const Trajectory& reference,
                                   std::int64_t tolerance_ns = 1'000'000);

struct RelativeError {
  ErrorStats translation_m;
  ErrorStats rotation_deg;
};
// RPE over pose pairs (i, j): j is the next associated pose (delta_m = 0) or the first one at least
// delta_m of reference path length after i. Error = (Tref_i^-1 Tref_j)^-1 (Test_i^-1 Test_j).
RelativeError relative_pose_error(const Trajectory& estimate, const Trajectory& reference, double delta_m,
                                  std::int64_t tolerance_ns = 1'000'000);

}  // namespace semmap::mapping
