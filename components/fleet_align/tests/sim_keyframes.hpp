#pragma once
// Keyframes from the simulator for the fleet_align tests: scans of a world at given true poses,
// range-cropped and voxel-filtered as the odometry's keyframes are (0.5-60 m, 0.2 m).

#include <random>
#include <string>
#include <vector>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/fleet_align/fleet_aligner.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/lidar.hpp"
#include "semmap/sim/raycaster.hpp"
#include "semmap/sim/route.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::fleet_align::testing {

inline sim::BuiltWorld load_world(const std::string& name) {
  return sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + name + ".yaml"));
}

// True sensor poses along the world's route, every step_s from t0_s to t1_s; reversed: heading the
// other way (a robot driving the route backwards past the same spots).
inline std::vector<Eigen::Isometry3d> route_poses(const sim::BuiltWorld& world, double t0_s, double t1_s, double step_s,
                                                  bool reversed) {
  const sim::RouteFollower route(world.world.route_m, 1.0, 0.6);
  std::vector<Eigen::Isometry3d> poses;
  for (double t = t0_s; t <= t1_s + 1e-9; t += step_s) {
    sim::Pose2 p = route.at(t);
    if (reversed) p.yaw_rad += M_PI;
    poses.push_back(sim::to_isometry(p, 1.2));
  }
  return poses;
}

// One keyframe per pose (a VLP-16-like lidar at azimuth_step_deg), its T_map_sensor = T_own_world * the true pose (the robot's own frame).
inline std::vector<AlignmentKeyframe> keyframes_at(const sim::BuiltWorld& world,
                                                   const std::vector<Eigen::Isometry3d>& T_world_sensor,
                                                   const Eigen::Isometry3d& T_own_world, std::uint32_t seed,
                                                   double azimuth_step_deg = 1.0) {
  const sim::Raycaster raycaster(world.boxes);
  sim::LidarOptions lidar;
  lidar.azimuth_step_deg = azimuth_step_deg;  // 1 deg: 5,760 rays, keeps the tests quick
  std::mt19937 rng(seed);
  std::vector<AlignmentKeyframe> out;
  for (std::size_t k = 0; k < T_world_sensor.size(); ++k) {
    AlignmentKeyframe kf;
    kf.id = k;
    kf.stamp_ns = static_cast<std::int64_t>(k + 1) * 1'000'000'000LL;
    kf.T_map_sensor = T_own_world * T_world_sensor[k];
    kf.cloud = voxel_filter(crop_range(sim::simulate_scan(raycaster, T_world_sensor[k], lidar, {}, rng), 0.5, 60.0), 0.2);
    out.push_back(std::move(kf));
  }
  return out;
}

inline Eigen::Isometry3d level_transform(double x_m, double y_m, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x_m, y_m, 0.0);
  return T;
}

}  // namespace semmap::fleet_align::testing
