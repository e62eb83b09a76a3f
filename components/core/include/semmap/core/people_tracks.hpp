#pragma once
// Tracked people: one observation per person and time step, in a fixed ground-plane frame.
// Two file formats:
//   THÖR-style CSV: "t,id,x,y,speed,heading" (s, -, m, m, m/s, rad), one optional header line
//     naming exactly those columns.
//   ETH obsmat.txt (ETH Walking Pedestrians): "frame id x z y vx vz vy", whitespace-separated, all
//     written as floats (1.0000000e+00); z is the unused vertical axis.

#include <cstdint>
#include <string>
#include <vector>

#include "semmap/core/resource_limits.hpp"

namespace semmap {

struct PersonObservation {
  double stamp_s = 0.0;
  std::int64_t person_id = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double speed_mps = 0.0;    // >= 0
  double heading_rad = 0.0;  // direction of motion, counter-clockwise from +x
};

// Throws ParseError with file and line for a line without exactly 6 comma-separated values, a value
// that is not a finite number, an id that is not an integer, a negative speed, or a header that is
// not "t,id,x,y,speed,heading", more rows than limits.max_elements (and, reading, a file that is
// not regular or is larger than limits.max_file_bytes). Blank lines are skipped; file order is kept.
std::vector<PersonObservation> read_thor_csv(const std::string& path, const ResourceLimits& limits = default_resource_limits());
std::vector<PersonObservation> parse_thor_csv(const std::string& text, const std::string& name_for_errors,
                                              const ResourceLimits& limits = default_resource_limits());

// Writes the header line, then numbers that read back exactly. Throws std::invalid_argument for a
// non-finite value or a negative speed, std::runtime_error when the file cannot be written.
void write_thor_csv(const std::string& path, const std::vector<PersonObservation>& observations);

// The ETH sequence (seq_eth) is annotated at 2.5 Hz (info.txt: "a timestep of 0.4 seconds") every
// 6th video frame, so its video runs at 15 fps: stamp_s = frame / 15 (OpenTraj's loader derives
// fps = frame step * 2.5 the same way; the file's velocities agree with 0.4 s per 6 frames).
// ETH's hotel sequence steps by 10 frames: pass 25 there.
inline constexpr double kEthSeqEthVideoFps = 15.0;

// stamp_s = frame / video_fps, x_m = x, y_m = y, speed_mps = hypot(vx, vy),
// heading_rad = atan2(vy, vx). Throws ParseError with file and line for a line without exactly 8
// values, a value that is not a finite number, or a frame or id that is not an integer (frames
// also >= 0), the limits as for THÖR; std::invalid_argument when video_fps is not positive and finite.
std::vector<PersonObservation> read_eth_obsmat(const std::string& path, double video_fps = kEthSeqEthVideoFps,
                                               const ResourceLimits& limits = default_resource_limits());
std::vector<PersonObservation> parse_eth_obsmat(const std::string& text, const std::string& name_for_errors,
                                                double video_fps = kEthSeqEthVideoFps,
                                                const ResourceLimits& limits = default_resource_limits());

}  // namespace semmap
