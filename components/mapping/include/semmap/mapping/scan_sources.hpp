#pragma once
// Where `semmap map` reads scans from: a directory of PCD/PLY files, a CARMEN 2D laser log, or a
// KITTI odometry sequence. Scans are read one at a time (a long run does not sit in memory).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/carmen.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"

namespace semmap::mapping {

struct ScanInput {
  PointCloud scan;  // sensor frame, stamp_ns set
  std::optional<Eigen::Isometry3d> wheel_T_odom_sensor;  // a wheel-odometry pose, when the source has one
};

class ScanSource {
 public:
  virtual ~ScanSource() = default;
  virtual std::size_t size() const = 0;
  // Throws ParseError naming the file for a scan that cannot be read.
  virtual ScanInput read(std::size_t index) const = 0;
  virtual bool planar() const = 0;  // 2D laser data (z = 0)
  virtual std::string description() const = 0;
  // Quirks of the input found when it was opened and how they are met, one line each, naming the
  // file (repeated stamps, a laser's error code read as no return); empty for a clean input.
  virtual std::vector<std::string> warnings() const { return {}; }
};

// What is wrong with a sequence of scan stamps, or nothing: all equal, all 0, repeated or going
// back in time. The mapper takes scans in file order and predicts motion per scan, not per second,
// so none of this stops mapping; the text says what was found and that.
std::optional<std::string> stamp_problem(const std::vector<std::int64_t>& stamps_ns);

// The laser's "no return" code of a log whose error readings sit below max_range_m: when at least
// 0.5 % of all readings (and 10) lie within 0.2 % of the log's largest reading (a saturated value
// repeated, e.g. 32.767 m = 0x7FFF mm of a SICK: 2.3 % of orebro's), the lowest of them; else nullopt.
std::optional<double> saturated_reading_m(const CarmenLog& log, double max_range_m);

// DIR/*.pcd and DIR/*.ply in name order. Stamps: from odometry_tum when given (one line per scan,
// its poses become the wheel-odometry prior), else index / rate_hz. Throws ParseError naming the
// directory when it holds no scan, or the TUM file when its line count differs from the scan count.
std::unique_ptr<ScanSource> open_scan_directory(const std::string& directory, const std::string& odometry_tum,
                                                double rate_hz);

// FLASER scans of a CARMEN log as z = 0 clouds; readings at or beyond max_range_m (the laser's
// "no return"), or at its saturated value (saturated_reading_m, with a warning), are dropped. The laser alone: ODOM and the FLASER poses are not used as input.
std::unique_ptr<ScanSource> open_carmen(const std::string& path, double max_range_m);
// The FLASER laser poses of the log as a trajectory (for evaluation: in the corrected logs they
// are the reference).
Trajectory carmen_laser_poses(const CarmenLog& log);
// A FLASER scan as a cloud (sensor frame, z = 0), beams of range in (0, max_range_m).
PointCloud carmen_scan_cloud(const LaserScan2D& scan, double max_range_m);

// KITTI odometry: DIR/velodyne/*.bin (or DIR/*.bin) in name order; stamps from DIR/times.txt (s,
// one per line) when present, else index / 10 Hz.
std::unique_ptr<ScanSource> open_kitti(const std::string& directory);

}  // namespace semmap::mapping
