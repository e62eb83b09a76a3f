#pragma once
// The paths the robots drove, from positions in stamp order: one robot's keyframes, or the fleet's
// poses, which interleave its robots (semmap/poses of the fleet lists every placed keyframe in
// stamp order, whoever made it).

#include <vector>

#include <Eigen/Core>

#include "semmap/storage/storage_finder.hpp"

namespace semmap::storage {

// A robot's consecutive keyframes lie about a metre apart, two robots' keyframes usually far
// apart: each position joins the path whose last position is nearest within max_step_m, else
// starts a path of its own.
inline constexpr double kPathStep_m = 3.0;
std::vector<RobotPath> robot_paths(const std::vector<Eigen::Vector2d>& positions_m, double max_step_m = kPathStep_m);

}  // namespace semmap::storage
