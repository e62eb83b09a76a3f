#pragma once
// A small synthetic scan sequence: a rectangular room with pillars, seen by a VLP-16-like lidar
// that drives a straight line through it. It is the embedded demo data and the test suite's input
// until the warehouse simulator exists; the scans are exact ray casts, so tests can expect exact
// geometry.

#include <cstdint>
#include <optional>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"

namespace semmap {

struct SyntheticScanOptions {
  int scan_count = 20;                 // scans in the sequence
  double room_length_m = 20.0;         // along x
  double room_width_m = 10.0;          // along y
  double wall_height_m = 4.0;
  double pillar_spacing_m = 3.0;       // pillars along both long walls, 1 m in from the wall
  double pillar_width_m = 0.3;
  double sensor_height_m = 1.0;        // above the floor
  double speed_mps = 1.0;              // along +x
  double scan_rate_hz = 10.0;
  int rings = 16;                      // lidar rings, evenly spread over the vertical field of view
  double vertical_fov_deg = 30.0;      // symmetric about the horizon (VLP-16: +-15 deg)
  int points_per_ring = 900;           // azimuth steps over 360 deg
  double max_range_m = 30.0;
  std::int64_t start_stamp_ns = 1'000'000'000;  // stamp of the first scan

  std::optional<OptionError> Validate() const;
};

struct SyntheticSequence {
  std::vector<PointCloud> scans;  // in the sensor frame, stamped, seq 0..n-1
  Trajectory T_map_sensor;        // ground truth, one pose per scan
};

SyntheticSequence make_synthetic_sequence(const SyntheticScanOptions& options);

}  // namespace semmap
