#include "semmap/sim/lidar.hpp"

#include <cmath>

namespace semmap::sim {

std::optional<OptionError> LidarOptions::Validate() const {
  if (auto e = require_in_range("rings", rings, 1, 256)) return e;
  if (auto e = require_in_range("vertical_fov_deg", vertical_fov_deg, 0.0, 180.0)) return e;
  if (auto e = require_in_range("azimuth_step_deg", azimuth_step_deg, 0.01, 10.0)) return e;
  if (auto e = require_in_range("rate_hz", rate_hz, 1e-3, 1e4)) return e;  // 1 mHz to 10 kHz
  if (auto e = require_non_negative("min_range_m", min_range_m)) return e;
  if (max_range_m <= min_range_m) return OptionError{"max_range_m", "must be > min_range_m"};
  if (auto e = require_non_negative("range_noise_m", range_noise_m)) return e;
  if (auto e = require_in_range("dropout_probability", dropout_probability, 0.0, 1.0)) return e;
  if (auto e = require_positive("mount_height_m", mount_height_m)) return e;
  return std::nullopt;
}

int LidarOptions::rays_per_scan() const {
  return rings * static_cast<int>(std::lround(360.0 / azimuth_step_deg));
}

PointCloud simulate_scan(const Raycaster& raycaster, const Eigen::Isometry3d& T_map_sensor, const LidarOptions& o,
                         std::span<const Box> people, std::mt19937& rng) {
  PointCloud scan;
  scan.frame_id = "sensor";
  const int steps = static_cast<int>(std::lround(360.0 / o.azimuth_step_deg));
  scan.points.reserve(static_cast<std::size_t>(o.rings * steps));
  scan.intensity.reserve(scan.points.capacity());
  std::normal_distribution<double> noise(0.0, o.range_noise_m > 0 ? o.range_noise_m : 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const Eigen::Vector3d origin = T_map_sensor.translation();
  const Eigen::Matrix3d R = T_map_sensor.rotation();
  for (int ring = 0; ring < o.rings; ++ring) {
    const double elevation =
        o.rings == 1 ? 0.0 : (-o.vertical_fov_deg / 2 + o.vertical_fov_deg * ring / (o.rings - 1)) * M_PI / 180.0;
    const double ce = std::cos(elevation), se = std::sin(elevation);
    for (int k = 0; k < steps; ++k) {
      const double azimuth = k * o.azimuth_step_deg * M_PI / 180.0;
      const Eigen::Vector3d dir_sensor(ce * std::cos(azimuth), ce * std::sin(azimuth), se);
      const auto hit = raycaster.cast(origin, R * dir_sensor, o.min_range_m, o.max_range_m, people);
      if (!hit) continue;
      if (o.dropout_probability > 0 && unit(rng) < o.dropout_probability) continue;
      const double range = hit->range_m + (o.range_noise_m > 0 ? noise(rng) : 0.0);
      if (range <= o.min_range_m) continue;
      scan.points.push_back((dir_sensor * range).cast<float>());
      scan.intensity.push_back(static_cast<float>(hit->label));
    }
  }
  return scan;
}

}  // namespace semmap::sim
