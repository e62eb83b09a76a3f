#pragma once
// Warehouse staff's corrections to detected pick-slots, kept in a YAML file of their own and
// applied on top of every detection run (docs/formats.md, "Pick-slot edits"):
//   remove:                      # slots that are not pick-slots
//     - {id: R03-left-02-1}      #   by id (ids are stable while the racks are)
//     - {x_m: 12.4, y_m: 7.9}    #   or by place: the detected slot nearest, within match_m
//                                #   (survives a re-detection that renumbers the racks)
//   add:                         # slots detection missed
//     - {id: dock-1, x_m: 30, y_m: 4, yaw_deg: 90}   # rack, side, along_m, depth_m optional
// An edit that matches nothing is reported, never dropped silently: the map changed or the edit is
// stale, and the user should know.

#include <optional>
#include <string>
#include <variant>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/pick_slots.hpp"

namespace semmap::shelves {

struct SlotEdits {
  struct RemoveAt {
    Eigen::Vector2d xy_m;
  };
  std::vector<std::variant<std::string, RemoveAt>> remove;
  std::vector<PickSlot> add;
  double match_m = 0.4;  // a remove-by-place takes the nearest slot within this
  std::string source;    // the file, for messages
};

struct SlotEditOutcome {
  std::vector<PickSlot> slots;
  std::size_t removed = 0, added = 0;
  std::vector<std::string> unmatched;  // the edits that matched nothing, described
};

// Strict: throws config::ConfigError naming the file, line and key for a malformed entry (an add
// without id or position, a duplicate id, a remove that is neither {id} nor {x_m, y_m}).
SlotEdits read_slot_edits(const std::string& path, const PickSlot& defaults);

// Removes first, then adds (an added id that a detected slot already has is reported and skipped).
SlotEditOutcome apply_slot_edits(std::vector<PickSlot> detected, const SlotEdits& edits);

}  // namespace semmap::shelves
