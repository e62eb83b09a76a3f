#pragma once
// A keyframe of the lidar odometry, as the pose graph consumes it.

#include <cstdint>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"

namespace semmap {

struct Keyframe {
  std::uint64_t id = 0;       // consecutive per robot, from 0
  std::int64_t stamp_ns = 0;  // the scan's stamp
  Eigen::Isometry3d T_odom_sensor = Eigen::Isometry3d::Identity();  // the odometry's frame
  // Uncertainty of T_previous_this = T_odom_previous^-1 T_odom_this (right perturbation); zero for
  // the first keyframe.
  Covariance6 covariance_from_previous = Covariance6::Zero();
  PointCloud cloud;  // sensor frame, range-cropped and voxel-filtered
};

}  // namespace semmap
