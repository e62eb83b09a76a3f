#include "semmap/mapping/scan_sources.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/text_fields.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/file_listing.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/mapping/stamp_facts.hpp"

namespace semmap::mapping {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> files_with_extensions(const std::string& directory, const std::vector<std::string>& extensions) {
  std::error_code ec;
  if (!fs::is_directory(directory, ec)) throw ParseError(directory, 0, "not a directory");
  return semmap::files_with_extensions(directory, extensions);
}

std::int64_t seconds_to_ns(double s) { return static_cast<std::int64_t>(std::llround(s * 1e9)); }

// The largest |stamp| in seconds whose nanoseconds fit an int64 (9.22e18 ns), with a margin.
constexpr double kMaxStampS = 9.2e9;

class CloudFileSource : public ScanSource {
 public:
  // stamps_file: where the stamps came from (named in the warning when they repeat), or "".
  CloudFileSource(std::vector<std::string> files, std::vector<std::int64_t> stamps_ns, Trajectory odometry,
                  std::string description, const std::string& stamps_file)
      : files_(std::move(files)), stamps_ns_(std::move(stamps_ns)), odometry_(std::move(odometry)),
        description_(std::move(description)) {
    if (stamps_file.empty()) return;
    if (auto problem = stamp_problem(stamps_ns_)) warnings_.push_back(stamps_file + ": " + *problem);
  }
  std::vector<std::string> warnings() const override { return warnings_; }
  std::size_t size() const override { return files_.size(); }
  ScanInput read(std::size_t index) const override {
    const std::string& path = files_.at(index);
    const std::string ext = fs::path(path).extension().string();
    ScanInput input;
    input.scan = ext == ".pcd" ? read_pcd(path) : ext == ".ply" ? read_ply(path) : read_kitti_bin(path);
    input.scan.frame_id = "sensor";
    input.scan.sensor_origin = Eigen::Vector3d::Zero();
    input.scan.stamp_ns = stamps_ns_.at(index);
    input.scan.seq = index;
    if (!odometry_.empty()) input.wheel_T_odom_sensor = odometry_.at(index).T_frame_body;
    return input;
  }
  bool planar() const override { return false; }
  std::string description() const override { return description_; }

 private:
  std::vector<std::string> files_;
  std::vector<std::int64_t> stamps_ns_;
  Trajectory odometry_;
  std::string description_;
  std::vector<std::string> warnings_;
};

class CarmenSource : public ScanSource {
 public:
  CarmenSource(CarmenLog log, double max_range_m, std::string path)
      : log_(std::move(log)), max_range_m_(max_range_m), path_(std::move(path)) {
    std::vector<std::int64_t> stamps;
    stamps.reserve(log_.front_scans.size());
    for (const auto& scan : log_.front_scans) stamps.push_back(seconds_to_ns(scan.stamp_s));
    if (auto problem = stamp_problem(stamps)) warnings_.push_back(path_ + ": " + *problem);
    if (auto saturated = saturated_reading_m(log_, max_range_m_)) {
      char line[256];
      std::snprintf(line, sizeof line,
                    "%s: readings of %.3f m and above (the log's largest, repeated: a laser error code) are taken as "
                    "no return, as those at or beyond %.1f m",
                    path_.c_str(), *saturated, max_range_m_);
      warnings_.push_back(line);
      max_range_m_ = *saturated;
    }
  }
  std::vector<std::string> warnings() const override { return warnings_; }
  std::size_t size() const override { return log_.front_scans.size(); }
  ScanInput read(std::size_t index) const override {
    ScanInput input;
    input.scan = carmen_scan_cloud(log_.front_scans.at(index), max_range_m_);
    input.scan.seq = index;
    return input;
  }
  bool planar() const override { return true; }
  std::string description() const override {
    return path_ + ": " + std::to_string(size()) + " FLASER scans (laser only; ODOM and poses not used)";
  }

 private:
  CarmenLog log_;
  double max_range_m_;
  std::string path_;
  std::vector<std::string> warnings_;
};

}  // namespace

std::optional<std::string> stamp_problem(const std::vector<std::int64_t>& stamps_ns) {
  if (stamps_ns.size() < 2) return std::nullopt;
  const StampFacts f = stamp_facts(stamps_ns);
  const std::string n = std::to_string(f.count);
  const std::string how = "; scans are taken in file order and motion is predicted per scan, so mapping goes on";
  if (f.distinct == 1) return "all " + n + " scans carry the same stamp" + (f.all_zero ? " (0)" : "") + how;
  if (f.increasing()) return std::nullopt;
  std::string text = n + " scans carry " + std::to_string(f.distinct) + " distinct stamps";
  if (f.backwards > 0) text += ", " + std::to_string(f.backwards) + " going back in time";
  return text + how;
}

std::optional<double> saturated_reading_m(const CarmenLog& log, double max_range_m) {
  double largest = 0.0;
  std::size_t total = 0;
  for (const auto& scan : log.front_scans) {
    for (double r : scan.ranges_m) {
      if (!(r > 0.0) || r >= max_range_m) continue;
      largest = std::max(largest, r);
      ++total;
    }
  }
  if (total == 0) return std::nullopt;
  const double band_m = largest * (1.0 - 0.002);
  std::size_t in_band = 0;
  double lowest = largest;
  for (const auto& scan : log.front_scans) {
    for (double r : scan.ranges_m) {
      if (r >= band_m && r < max_range_m) {
        ++in_band;
        lowest = std::min(lowest, r);
      }
    }
  }
  if (in_band < 10 || static_cast<double>(in_band) < 0.005 * static_cast<double>(total)) return std::nullopt;
  return lowest;
}

std::unique_ptr<ScanSource> open_scan_directory(const std::string& directory, const std::string& odometry_tum,
                                                double rate_hz) {
  std::vector<std::string> files = files_with_extensions(directory, {".pcd", ".ply"});
  if (files.empty()) throw ParseError(directory, 0, "no .pcd or .ply scans in the directory");
  std::vector<std::int64_t> stamps(files.size());
  Trajectory odometry;
  if (!odometry_tum.empty()) {
    odometry = read_tum(odometry_tum);
    if (odometry.size() != files.size()) {
      throw ParseError(odometry_tum, 0, std::to_string(odometry.size()) + " poses for " + std::to_string(files.size()) +
                                            " scans in " + directory + " (need one per scan)");
    }
    for (std::size_t i = 0; i < files.size(); ++i) stamps[i] = odometry[i].stamp_ns;
  } else {
    if (!(rate_hz > 0)) throw std::invalid_argument("scan rate must be > 0 Hz");
    for (std::size_t i = 0; i < files.size(); ++i) stamps[i] = seconds_to_ns(static_cast<double>(i) / rate_hz);
  }
  const std::string description = directory + ": " + std::to_string(files.size()) + " scans" +
                                  (odometry.empty() ? "" : ", wheel odometry from " + odometry_tum);
  return std::make_unique<CloudFileSource>(std::move(files), std::move(stamps), std::move(odometry), description,
                                           odometry_tum);
}

PointCloud carmen_scan_cloud(const LaserScan2D& scan, double max_range_m) {
  PointCloud cloud;
  cloud.frame_id = "sensor";
  cloud.stamp_ns = seconds_to_ns(scan.stamp_s);
  cloud.points.reserve(scan.ranges_m.size());
  for (std::size_t i = 0; i < scan.ranges_m.size(); ++i) {
    const double r = scan.ranges_m[i];
    if (!(r > 0.0) || r >= max_range_m) continue;
    const double a = scan.angle_min_rad + static_cast<double>(i) * scan.angle_increment_rad;
    cloud.points.emplace_back(static_cast<float>(r * std::cos(a)), static_cast<float>(r * std::sin(a)), 0.0f);
  }
  return cloud;
}

Trajectory carmen_laser_poses(const CarmenLog& log) {
  Trajectory poses;
  poses.reserve(log.front_scans.size());
  for (const auto& scan : log.front_scans) {
    PoseStamped p;
    p.stamp_ns = seconds_to_ns(scan.stamp_s);
    p.T_frame_body.translation() = Eigen::Vector3d(scan.laser_pose.x(), scan.laser_pose.y(), 0.0);
    p.T_frame_body.linear() = Eigen::AngleAxisd(scan.laser_pose.z(), Eigen::Vector3d::UnitZ()).toRotationMatrix();
    poses.push_back(p);
  }
  return poses;
}

std::unique_ptr<ScanSource> open_carmen(const std::string& path, double max_range_m) {
  CarmenLog log = read_carmen(path);
  if (log.front_scans.empty()) throw ParseError(path, 0, "no FLASER scans in the log");
  return std::make_unique<CarmenSource>(std::move(log), max_range_m, path);
}

std::unique_ptr<ScanSource> open_kitti(const std::string& directory) {
  const std::string velodyne = directory + "/velodyne";
  std::error_code ec;
  const std::string scan_dir = fs::is_directory(velodyne, ec) ? velodyne : directory;
  std::vector<std::string> files = files_with_extensions(scan_dir, {".bin"});
  if (files.empty()) throw ParseError(scan_dir, 0, "no KITTI .bin scans in the directory");
  std::vector<std::int64_t> stamps(files.size());
  const std::string times_path = directory + "/times.txt";
  const bool have_times = fs::exists(times_path, ec);
  if (have_times) {
    // Strict: a line is one finite number of seconds, whole, in int64 nanoseconds' range.
    const std::string content = read_bounded_file(times_path);
    std::size_t n = 0, line_no = 0;
    for (std::size_t begin = 0; begin < content.size();) {
      std::size_t end = content.find('\n', begin);
      if (end == std::string::npos) end = content.size();
      const std::string_view line = text::trim(std::string_view(content).substr(begin, end - begin));
      begin = end + 1;
      ++line_no;
      if (line.empty()) continue;
      if (n >= files.size()) throw ParseError(times_path, line_no, "more stamps than scans");
      double t = 0;
      if (!text::parse_finite(line, t)) {
        throw ParseError(times_path, line_no, "not a time in seconds (one finite number per line): '" + std::string(line) + "'");
      }
      if (!(std::abs(t) <= kMaxStampS)) {
        throw ParseError(times_path, line_no, "time " + std::string(line) + " s is beyond +-9.2e9 s (int64 nanoseconds)");
      }
      stamps[n++] = seconds_to_ns(t);
    }
    if (n != files.size()) {
      throw ParseError(times_path, 0, std::to_string(n) + " stamps for " + std::to_string(files.size()) + " scans");
    }
  } else {
    for (std::size_t i = 0; i < files.size(); ++i) stamps[i] = seconds_to_ns(static_cast<double>(i) / 10.0);
  }
  const std::string description = scan_dir + ": " + std::to_string(files.size()) + " KITTI scans";
  return std::make_unique<CloudFileSource>(std::move(files), std::move(stamps), Trajectory{}, description,
                                           have_times ? times_path : std::string());
}

}  // namespace semmap::mapping
