#pragma once
// A spinning multi-ring lidar (default: Velodyne VLP-16) and the robot that carries it.

#include <cstdint>
#include <optional>
#include <random>
#include <span>

#include <Eigen/Geometry>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/sim/raycaster.hpp"

namespace semmap::sim {

struct LidarOptions {
  int rings = 16;
  double vertical_fov_deg = 30.0;    // symmetric about the horizon
  double azimuth_step_deg = 0.2;
  double rate_hz = 10.0;
  double min_range_m = 0.5;
  double max_range_m = 100.0;
  double range_noise_m = 0.01;       // standard deviation of Gaussian range noise
  double dropout_probability = 0.01; // share of returns lost
  double mount_height_m = 1.2;       // above the floor

  std::optional<OptionError> Validate() const;
  int rays_per_scan() const;
};

// One scan from the sensor pose T_map_sensor: points in the sensor frame, intensity = the surface
// label of what each ray hit (SurfaceLabel as a number), so tests and evaluators know the truth.
PointCloud simulate_scan(const Raycaster& raycaster, const Eigen::Isometry3d& T_map_sensor, const LidarOptions& options,
                         std::span<const Box> people, std::mt19937& rng);

}  // namespace semmap::sim
