#pragma once
// TUM RGB-D trajectories: one line per pose, "timestamp tx ty tz qx qy qz qw" (s, m, unit
// quaternion), '#' starts a comment line.

#include <string>

#include "semmap/core/pose.hpp"
#include "semmap/core/resource_limits.hpp"

namespace semmap {

// Throws ParseError with file and line for a line with the wrong number of fields, a value that is
// not a number, or a quaternion that is not of unit length (|q| off by more than 1e-3), more poses
// than limits.max_elements; read_tum also for a file that is not regular or is over max_file_bytes.
Trajectory read_tum(const std::string& path, const ResourceLimits& limits = default_resource_limits());
Trajectory parse_tum(const std::string& text, const std::string& name_for_errors,
                     const ResourceLimits& limits = default_resource_limits());
void write_tum(const std::string& path, const Trajectory& trajectory);
// One TUM line without its newline, the stamp printed exactly from its nanoseconds (for writers
// that append pose by pose).
std::string tum_line(const PoseStamped& pose);

}  // namespace semmap
