#include "semmap/shelves/slot_edits.hpp"

#include <cmath>
#include <limits>
#include <set>

#include "semmap/core/config.hpp"
#include "semmap/core/format.hpp"

namespace semmap::shelves {

SlotEdits read_slot_edits(const std::string& path, const PickSlot& defaults) {
  const config::Node root = config::Node::load_file(path);
  SlotEdits edits;
  edits.source = path;
  edits.match_m = root.optional("match_m", edits.match_m);
  root.check(require_positive("match_m", edits.match_m));
  for (const config::Node& r : root.optional_children("remove")) {
    const bool by_id = r.has("id"), by_place = r.has("x_m") || r.has("y_m");
    if (by_id == by_place) r.fail("id", "give either id or x_m and y_m");
    if (by_id) edits.remove.emplace_back(r.required<std::string>("id"));
    else edits.remove.emplace_back(SlotEdits::RemoveAt{{r.required<double>("x_m"), r.required<double>("y_m")}});
  }
  std::set<std::string> ids;
  for (const config::Node& a : root.optional_children("add")) {
    PickSlot slot = defaults;
    slot.id = a.required<std::string>("id");
    if (!ids.insert(slot.id).second) a.fail("id", "duplicate id '" + slot.id + "'");
    slot.rack = a.optional<std::string>("rack", "");
    slot.side = a.optional<std::string>("side", "");
    slot.center_m = {a.required<double>("x_m"), a.required<double>("y_m"), a.optional("z_m", 0.0)};
    slot.yaw_rad = a.optional("yaw_deg", 0.0) * M_PI / 180.0;
    slot.along_m = a.optional("along_m", defaults.along_m);
    slot.depth_m = a.optional("depth_m", defaults.depth_m);
    slot.in_production = true;
    slot.score = 1.0;  // a person said so
    if (!slot.center_m.allFinite() || !std::isfinite(slot.yaw_rad)) a.fail("x_m", "must be finite numbers");
    a.check(require_positive("along_m", slot.along_m));
    a.check(require_positive("depth_m", slot.depth_m));
    edits.add.push_back(std::move(slot));
  }
  root.check_all_keys_used();
  return edits;
}

SlotEditOutcome apply_slot_edits(std::vector<PickSlot> detected, const SlotEdits& edits) {
  SlotEditOutcome out;
  std::vector<bool> removed(detected.size(), false);
  for (const auto& edit : edits.remove) {
    std::size_t hit = detected.size();
    if (const auto* id = std::get_if<std::string>(&edit)) {
      for (std::size_t i = 0; i < detected.size(); ++i) {
        if (!removed[i] && detected[i].id == *id) hit = i;
      }
      if (hit == detected.size()) out.unmatched.push_back("remove " + *id + ": no detected slot has this id");
    } else {
      const Eigen::Vector2d& at = std::get<SlotEdits::RemoveAt>(edit).xy_m;
      double nearest = std::numeric_limits<double>::infinity();
      for (std::size_t i = 0; i < detected.size(); ++i) {
        const double d = (detected[i].center_m.head<2>() - at).norm();
        if (!removed[i] && d <= edits.match_m && d < nearest) {
          nearest = d;
          hit = i;
        }
      }
      if (hit == detected.size()) {
        out.unmatched.push_back("remove at (" + format_number(at.x()) + ", " + format_number(at.y()) +
                                "): no detected slot within " + format_number(edits.match_m) + " m");
      }
    }
    if (hit < detected.size()) {
      removed[hit] = true;
      ++out.removed;
    }
  }
  std::set<std::string> ids;
  for (std::size_t i = 0; i < detected.size(); ++i) {
    if (removed[i]) continue;
    ids.insert(detected[i].id);
    out.slots.push_back(std::move(detected[i]));
  }
  for (const PickSlot& slot : edits.add) {
    if (!ids.insert(slot.id).second) {
      out.unmatched.push_back("add " + slot.id + ": a detected slot already has this id (not added)");
      continue;
    }
    out.slots.push_back(slot);
    ++out.added;
  }
  return out;
}

}  // namespace semmap::shelves
