#pragma once
// Poses and their uncertainty as the algorithms use them (Eigen types, double precision).

#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace semmap {

// Covariance over the tangent (tx, ty, tz, rx, ry, rz), m and rad, perturbation on the right.
using Covariance6 = Eigen::Matrix<double, 6, 6>;

struct PoseStamped {
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d T_frame_body = Eigen::Isometry3d::Identity();
};

using Trajectory = std::vector<PoseStamped>;

}  // namespace semmap
