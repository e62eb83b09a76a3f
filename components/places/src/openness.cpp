#include "semmap/places/openness.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

namespace semmap::places {

std::optional<OptionError> OpennessOptions::Validate() const {
  if (azimuth_sectors < 4) {
    return OptionError{"azimuth_sectors", "must be >= 4 (got " + std::to_string(azimuth_sectors) + ")"};
  }
  if (auto e = require_in_range("band_below_m", band_below_m, 1e-3, 100.0)) return e;
  if (auto e = require_in_range("band_above_m", band_above_m, 1e-3, 100.0)) return e;
  if (!(min_range_m >= 0.0) || !std::isfinite(min_range_m)) {
    return OptionError{"min_range_m", "must be a finite number >= 0 (got " + std::to_string(min_range_m) + ")"};
  }
  if (range_edges_m.empty()) return OptionError{"range_edges_m", "must hold at least one range"};
  for (std::size_t i = 0; i < range_edges_m.size(); ++i) {
    const double previous = i == 0 ? min_range_m : range_edges_m[i - 1];
    if (!(range_edges_m[i] > previous) || !std::isfinite(range_edges_m[i])) {
      return OptionError{"range_edges_m", "must be finite, increasing and above min_range_m (entry " + std::to_string(i) +
                                              " is " + std::to_string(range_edges_m[i]) + ")"};
    }
  }
  return std::nullopt;
}

Eigen::VectorXd openness_histogram(const PointCloud& scan_sensor, const OpennessOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("OpennessOptions." + e->field + ": " + e->rule);
  const int sectors = options.azimuth_sectors;
  std::vector<double> free_range_m(static_cast<std::size_t>(sectors), std::numeric_limits<double>::infinity());
  const Eigen::Vector3f origin = scan_sensor.sensor_origin.cast<float>();
  const double sector_rad = 2.0 * std::numbers::pi / sectors;
  for (const Eigen::Vector3f& p : scan_sensor.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3f d = p - origin;
    if (d.z() < -options.band_below_m || d.z() > options.band_above_m) continue;
    const double range_m = std::hypot(static_cast<double>(d.x()), static_cast<double>(d.y()));
    if (range_m < options.min_range_m) continue;
    const double azimuth = std::atan2(static_cast<double>(d.y()), static_cast<double>(d.x())) + std::numbers::pi;
    const int s = std::clamp(static_cast<int>(azimuth / sector_rad), 0, sectors - 1);
    double& nearest = free_range_m[static_cast<std::size_t>(s)];
    nearest = std::min(nearest, range_m);
  }
  Eigen::VectorXd shares = Eigen::VectorXd::Zero(options.size());
  for (double r : free_range_m) {
    const auto bin = std::upper_bound(options.range_edges_m.begin(), options.range_edges_m.end(), r) -
                     options.range_edges_m.begin();
    shares(bin) += 1.0;
  }
  return shares / static_cast<double>(sectors);
}

}  // namespace semmap::places
