#pragma once
// Pick-slots: pallet places at floor level on the accessible sides of racks. The simulator writes
// its ground truth in this type and format, and shelf detection writes its detections in the same,
// so one evaluator (semmap eval-shelves) compares both. Format: docs/formats.md, "Pick-slot JSON".

#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/resource_limits.hpp"

namespace semmap {

struct PickSlot {
  std::string id;            // unique in its file; the simulator's: "<rack>-<side>-<bay>-<slot>", e.g. "A-left-03-1"
  std::string rack;
  std::string side;          // left or right of the rack's long axis
  int bay = 0;               // the simulator's bay index; not in the file (reads back as 0)
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();  // floor level (z = 0), map frame
  double yaw_rad = 0.0;      // direction of the rack's long axis
  double along_m = 0.8;      // extent along the rack
  double depth_m = 1.2;      // extent into the rack
  bool in_production = true;
  double score = 1.0;        // detection confidence; 1 for ground truth
};

// {"frame": "map", "units": {"angle": "rad", "length": "m"}, "pick_slots": [{"along", "depth",
// "id", "in_production", "rack", "score", "side", "x", "y", "yaw", "z"}, ...]}, keys in that
// (alphabetical) order, one space of indentation. Throws std::invalid_argument naming the slot for
// a non-finite number (JSON has none).
std::string pick_slots_json(const std::vector<PickSlot>& slots);

// Strict reading: throws ParseError naming the file, and the slot index and key, for malformed
// JSON, a missing key, a value of the wrong type, a non-finite number, an extent that is not > 0,
// a frame other than "map", or a duplicate id. Keys it does not know are ignored (room to grow).
std::vector<PickSlot> parse_pick_slots(const std::string& text, const std::string& name_for_errors,
                                       const ResourceLimits& limits = default_resource_limits());
// ParseError when it cannot be read, is not a regular file or is larger than limits.max_file_bytes.
std::vector<PickSlot> read_pick_slots(const std::string& path, const ResourceLimits& limits = default_resource_limits());

// The slot's footprint in the map frame: along_m along yaw, depth_m across, counter-clockwise.
std::vector<Eigen::Vector2d> pick_slot_footprint_m(const PickSlot& slot);

// Writes `path` (the JSON above) and beside it, same stem with .geojson, the GeoJSON layer
// "pick_slots": one Polygon (the footprint) per slot with its id, rack, side, yaw, along, depth,
// in_production and score as properties. Throws std::runtime_error naming a file it cannot write.
void write_pick_slots(const std::string& path, const std::vector<PickSlot>& slots);

}  // namespace semmap
