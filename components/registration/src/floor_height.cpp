#include "semmap/registration/floor_height.hpp"

#include <cmath>
#include <cstddef>
#include <map>

namespace semmap {

std::optional<OptionError> FloorHeightOptions::Validate() const {
  if (auto e = require_non_negative("min_depth_below_sensor_m", min_depth_below_sensor_m)) return e;
  if (auto e = require_positive("bin_m", bin_m)) return e;
  if (auto e = require_in_range("min_share", min_share, 0.0, 1.0)) return e;
  if (auto e = require_in_range("min_points", min_points, 1, 1000000000)) return e;
  return std::nullopt;
}

std::optional<double> estimate_floor_z(const PointCloud& scan, const FloorHeightOptions& options) {
  const double top = scan.sensor_origin.z() - options.min_depth_below_sensor_m;
  std::map<long, std::size_t> votes;
  std::size_t voters = 0;
  for (const auto& p : scan.points) {
    if (!p.allFinite() || p.z() > top) continue;
    ++votes[std::lround(std::floor(p.z() / options.bin_m))];
    ++voters;
  }
  if (voters < static_cast<std::size_t>(options.min_points)) return std::nullopt;
  long best_bin = 0;
  std::size_t best = 0;
  for (const auto& [bin, count] : votes) {
    if (count > best) {
      best = count;
      best_bin = bin;
    }
  }
  if (static_cast<double>(best) < options.min_share * static_cast<double>(voters)) return std::nullopt;
  const double centre = (static_cast<double>(best_bin) + 0.5) * options.bin_m;
  double sum = 0.0;
  std::size_t n = 0;
  for (const auto& p : scan.points) {
    if (!p.allFinite() || p.z() > top || std::abs(p.z() - centre) > options.bin_m) continue;
    sum += p.z();
    ++n;
  }
  return sum / static_cast<double>(n);
}

}  // namespace semmap
