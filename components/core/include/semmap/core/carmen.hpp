#pragma once
// CARMEN 2D laser logs (the Radish data sets): one message per line, first word the message kind.
// Read: FLASER (front laser, old format) and ODOM; every other kind (PARAM, SYNC, RLASER, TRUEPOS,
// ROBOTLASER1, RAWLASER1..4, NEFF, ...) is counted and skipped; '#' starts a comment line.
//   FLASER n r_1 .. r_n x y theta odom_x odom_y odom_theta ipc_timestamp ipc_hostname logger_timestamp
//   ODOM x y theta tv rv accel ipc_timestamp ipc_hostname logger_timestamp
// Units: m, rad, s, m/s, rad/s, m/s^2.
//
// Beam angles: FLASER does not store them. We use exactly what CARMEN's own reader assumes for it
// (readlog.c, carmen_string_to_robot_laser_message_orig): the first beam at -pi/2 in the laser frame
// (x ahead, y left, counter-clockwise positive) and the step carmen_laser_guess_angle_increment()
// gives: 1 deg for 180 or 181 beams, 0.5 deg for 360 or 361, 0.25 deg for 400 or 401, otherwise
// pi / (n - 1). So 180 beams span -90 .. +89 deg, 181 beams -90 .. +90 deg.

#include <cstddef>
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/resource_limits.hpp"

namespace semmap {

struct LaserScan2D {
  double stamp_s = 0.0;            // ipc_timestamp: when the scan was taken
  std::vector<float> ranges_m;     // beam i at angle_min_rad + i * angle_increment_rad
  double angle_min_rad = 0.0;
  double angle_increment_rad = 0.0;
  Eigen::Vector3d laser_pose = Eigen::Vector3d::Zero();  // (x_m, y_m, theta_rad) of the laser, log's world frame
  Eigen::Vector3d odom_pose = Eigen::Vector3d::Zero();   // (x_m, y_m, theta_rad) of the robot, odometry frame
  std::string host = "nohost";     // ipc_hostname, one word
  double logger_stamp_s = 0.0;     // when the logger wrote the line
};

struct Odometry2D {
  double stamp_s = 0.0;  // ipc_timestamp
  Eigen::Vector3d pose = Eigen::Vector3d::Zero();  // (x_m, y_m, theta_rad), odometry frame
  double tv_mps = 0.0;        // translational velocity
  double rv_radps = 0.0;      // rotational velocity
  double accel_mps2 = 0.0;
  std::string host = "nohost";
  double logger_stamp_s = 0.0;
};

struct CarmenLog {
  std::vector<LaserScan2D> front_scans;  // FLASER, in file order
  std::vector<Odometry2D> odometry;      // ODOM, in file order
  std::map<std::string, std::size_t> skipped_messages;  // other kinds by first word; comments not counted
};

// FLASER's beam geometry for a scan of `num_readings` beams (see above).
inline constexpr double kCarmenFlaserAngleMinRad = -1.57079632679489661923;  // -pi/2
double carmen_flaser_angle_increment_rad(std::size_t num_readings);

// Limits on FLASER's count (a SICK has at most 401 beams; more is a corrupt line).
inline constexpr std::size_t kCarmenMinReadings = 2;
inline constexpr std::size_t kCarmenMaxReadings = 10000;
// The longest line read (10000 readings of 25 characters fit four times over); a longer one is
// refused before it is split, so a gzip stream without newlines cannot grow one line for ever.
inline constexpr std::size_t kCarmenMaxLineBytes = 1u << 20;

// Throws ParseError with file and line for a FLASER or ODOM line with the wrong number of fields, a
// count outside [kCarmenMinReadings, kCarmenMaxReadings], a value that is not a finite number, or a
// negative range, a line longer than kCarmenMaxLineBytes, more FLASER and ODOM messages than
// limits.max_elements, or parsed messages (with their ranges, hosts and the skipped kinds) that
// would take more than limits.max_decompressed_bytes of memory: a dense FLASER line of 32 bytes
// parses to ~170, so bounding the text alone does not bound the log. Lines of other kinds are not
// checked.
CarmenLog parse_carmen(const std::string& text, const std::string& name_for_errors,
                       const ResourceLimits& limits = default_resource_limits());

// Plain text, or gzip (recognised by its magic bytes, not the file name), parsed as it inflates so
// that the text is never held whole. A corrupt or truncated gzip stream, or one inflating to more
// than limits.max_decompressed_bytes, is a ParseError naming the file (line 0), as is a file that
// is not regular or is larger than limits.max_file_bytes. The parsed log is bounded as parse_carmen
// says, so memory stays within about the file plus max_decompressed_bytes.
CarmenLog read_carmen(const std::string& path, const ResourceLimits& limits = default_resource_limits());

// Plain text: FLASER and ODOM lines, each list in its own order, interleaved by stamp as a merge
// of two sorted lists would (odometry first on equal stamps), so read_carmen gives both lists back
// unchanged; skipped_messages cannot be written back. Numbers are printed so they read back exactly.
// Throws std::invalid_argument for a scan whose angles are not the FLASER ones for its count, a
// count outside the limits, a negative or non-finite value, or a host that is empty or has spaces;
// std::runtime_error when the file cannot be written.
void write_carmen(const std::string& path, const CarmenLog& log);

}  // namespace semmap
