#pragma once
// People detections without identities, as a detector writes them: one row per detected person and
// scan, positions in the map's ground-plane frame. CSV, comma-separated:
//   plain:      "t,x,y" (s, m, m), no header needed;
//   with a header naming its columns: t, x and y are required, robot_id is read when present (one
//   detector per robot), any other column is ignored (semmap simulate's people/detections.csv also
//   has true_positive and person_id, the simulator's truth, which a tracker must not see).
// Rows sharing a stamp (and robot) are one scan.

#include <string>
#include <vector>

#include "semmap/core/resource_limits.hpp"

namespace semmap {

struct PersonDetection {
  double stamp_s = 0.0;
  std::string robot_id;  // empty without a robot_id column
  double x_m = 0.0;
  double y_m = 0.0;
};

// Throws ParseError with file and line for a header without t, x or y, a row with another number of
// fields than the header (3 without one), a stamp or position that is not a finite number, more rows
// than limits.max_elements (and, reading, a file that is not regular or is larger than
// limits.max_file_bytes). Blank lines are skipped; file order is kept.
std::vector<PersonDetection> read_people_detections_csv(const std::string& path,
                                                        const ResourceLimits& limits = default_resource_limits());
std::vector<PersonDetection> parse_people_detections_csv(const std::string& text, const std::string& name_for_errors,
                                                         const ResourceLimits& limits = default_resource_limits());

}  // namespace semmap
