#include "semmap/registration/floor_height.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <vector>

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
  // The most common bin, the lowest of equals: sorted bins, counted run by run (no per-point
  // allocation on the odometry's path).
  std::vector<long> bins;
  for (const auto& p : scan.points)
    if (p.allFinite() && p.z() <= top) bins.push_back(std::lround(std::floor(p.z() / options.bin_m)));
  const std::size_t voters = bins.size();
  if (voters < static_cast<std::size_t>(options.min_points)) return std::nullopt;
  std::sort(bins.begin(), bins.end());
  long best_bin = 0;
  std::size_t best = 0;
  for (std::size_t run_start = 0; run_start < voters;) {
    std::size_t run_end = run_start;
    while (run_end < voters && bins[run_end] == bins[run_start]) ++run_end;
    if (run_end - run_start > best) {
      best = run_end - run_start;
      best_bin = bins[run_start];
    }
    run_start = run_end;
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
