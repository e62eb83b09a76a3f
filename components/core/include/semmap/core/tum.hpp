#pragma once
// TUM RGB-D trajectories: one line per pose, "timestamp tx ty tz qx qy qz qw" (s, m, unit
// quaternion), '#' starts a comment line.

#include <string>

#include "semmap/core/pose.hpp"

namespace semmap {

// Throws ParseError with file and line for a line with the wrong number of fields, a value that is
// not a number, or a quaternion that is not of unit length (|q| off by more than 1e-3).
Trajectory read_tum(const std::string& path);
Trajectory parse_tum(const std::string& text, const std::string& name_for_errors);
void write_tum(const std::string& path, const Trajectory& trajectory);
// One TUM line without its newline, the stamp printed exactly from its nanoseconds (for writers
// that append pose by pose).
std::string tum_line(const PoseStamped& pose);

}  // namespace semmap
