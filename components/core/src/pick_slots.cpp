#include "semmap/core/pick_slots.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/geojson.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

// nlohmann::json (not ordered_json) sorts keys: the simulator's files have always been written so,
// and staying byte-identical keeps old ground truth diffable against new.
using Json = nlohmann::json;

std::string slot_where(std::size_t index, const std::string& key) {
  return "pick_slots[" + std::to_string(index) + "]." + key;
}

const Json& member(const Json& object, const std::string& key, const std::string& file, const std::string& where) {
  const auto it = object.find(key);
  if (it == object.end()) throw ParseError(file, 0, where + ": missing key");
  return *it;
}

std::string string_at(const Json& slot, const std::string& key, const std::string& file, std::size_t index) {
  const std::string where = slot_where(index, key);
  const Json& value = member(slot, key, file, where);
  if (!value.is_string()) throw ParseError(file, 0, where + ": must be a string (got " + value.dump() + ")");
  return value.get<std::string>();
}

double number_at(const Json& slot, const std::string& key, const std::string& file, std::size_t index) {
  const std::string where = slot_where(index, key);
  const Json& value = member(slot, key, file, where);
  if (!value.is_number()) throw ParseError(file, 0, where + ": must be a number (got " + value.dump() + ")");
  const double number = value.get<double>();
  // The parser refuses 1e999 itself; this guards parse_pick_slots against any other source of inf.
  if (!std::isfinite(number)) throw ParseError(file, 0, where + ": must be finite");
  return number;
}

bool bool_at(const Json& slot, const std::string& key, const std::string& file, std::size_t index) {
  const std::string where = slot_where(index, key);
  const Json& value = member(slot, key, file, where);
  if (!value.is_boolean()) throw ParseError(file, 0, where + ": must be true or false (got " + value.dump() + ")");
  return value.get<bool>();
}

}  // namespace

std::string pick_slots_json(const std::vector<PickSlot>& slots) {
  Json j;
  j["frame"] = "map";
  j["units"] = {{"length", "m"}, {"angle", "rad"}};
  j["pick_slots"] = Json::array();
  for (const PickSlot& s : slots) {
    // JSON has no NaN or infinity (the library would write null, which reads back as an error).
    if (!s.center_m.allFinite() || !std::isfinite(s.yaw_rad) || !std::isfinite(s.along_m) ||
        !std::isfinite(s.depth_m) || !std::isfinite(s.score)) {
      throw std::invalid_argument("pick slot " + s.id + ": a number is not finite");
    }
    j["pick_slots"].push_back({{"id", s.id}, {"rack", s.rack}, {"side", s.side}, {"x", s.center_m.x()},
                               {"y", s.center_m.y()}, {"z", s.center_m.z()}, {"yaw", s.yaw_rad}, {"along", s.along_m},
                               {"depth", s.depth_m}, {"in_production", s.in_production}, {"score", s.score}});
  }
  return j.dump(1);
}

std::vector<PickSlot> parse_pick_slots(const std::string& text, const std::string& name_for_errors,
                                       const ResourceLimits& limits) {
  const std::string& file = name_for_errors;
  Json root;
  try {
    root = Json::parse(text);
  } catch (const Json::exception& e) {  // parse_error, or out_of_range for a number like 1e999
    throw ParseError(file, 0, std::string("not valid JSON: ") + e.what());
  }
  if (!root.is_object()) throw ParseError(file, 0, "must be a JSON object with \"frame\" and \"pick_slots\"");
  const Json& frame = member(root, "frame", file, "frame");
  if (!frame.is_string() || frame.get<std::string>() != "map") {
    throw ParseError(file, 0, "frame: must be \"map\" (got " + frame.dump() + ")");
  }
  const Json& list = member(root, "pick_slots", file, "pick_slots");
  if (!list.is_array()) throw ParseError(file, 0, "pick_slots: must be an array (got " + list.dump() + ")");

  if (list.size() > limits.max_elements) {
    throw ParseError(file, 0, "pick_slots: " + std::to_string(list.size()) + " slots, more than the limit max_elements = " +
                                  std::to_string(limits.max_elements));
  }
  std::vector<PickSlot> slots;
  slots.reserve(list.size());
  std::set<std::string> ids;
  for (std::size_t i = 0; i < list.size(); ++i) {
    const Json& entry = list[i];
    if (!entry.is_object()) throw ParseError(file, 0, "pick_slots[" + std::to_string(i) + "]: must be an object");
    PickSlot s;
    s.id = string_at(entry, "id", file, i);
    s.rack = string_at(entry, "rack", file, i);
    s.side = string_at(entry, "side", file, i);
    s.center_m = {number_at(entry, "x", file, i), number_at(entry, "y", file, i), number_at(entry, "z", file, i)};
    s.yaw_rad = number_at(entry, "yaw", file, i);
    s.along_m = number_at(entry, "along", file, i);
    s.depth_m = number_at(entry, "depth", file, i);
    s.in_production = bool_at(entry, "in_production", file, i);
    s.score = number_at(entry, "score", file, i);
    if (s.along_m <= 0) throw ParseError(file, 0, slot_where(i, "along") + ": must be > 0");
    if (s.depth_m <= 0) throw ParseError(file, 0, slot_where(i, "depth") + ": must be > 0");
    // Evaluation reports slots by id, so two with one id would be indistinguishable.
    if (!ids.insert(s.id).second) throw ParseError(file, 0, slot_where(i, "id") + ": duplicate id \"" + s.id + "\"");
    slots.push_back(std::move(s));
  }
  return slots;
}

std::vector<PickSlot> read_pick_slots(const std::string& path, const ResourceLimits& limits) {
  return parse_pick_slots(read_bounded_file(path, limits), path, limits);
}

std::vector<Eigen::Vector2d> pick_slot_footprint_m(const PickSlot& slot) {
  const Eigen::Vector2d c = slot.center_m.head<2>();
  const Eigen::Vector2d u(std::cos(slot.yaw_rad), std::sin(slot.yaw_rad)), v(-u.y(), u.x());
  const double a = slot.along_m / 2, d = slot.depth_m / 2;
  return {c - a * u - d * v, c + a * u - d * v, c + a * u + d * v, c - a * u + d * v};
}

void write_pick_slots(const std::string& path, const std::vector<PickSlot>& slots) {
  const std::string json = pick_slots_json(slots);
  std::vector<GeoFeature> features;
  features.reserve(slots.size());
  for (const PickSlot& s : slots) {
    GeoFeature f;
    f.kind = GeoFeature::Kind::kPolygon;
    f.coordinates_m = pick_slot_footprint_m(s);
    f.properties = {{"id", s.id},           {"rack", s.rack},       {"side", s.side},
                    {"yaw", s.yaw_rad},     {"along", s.along_m},   {"depth", s.depth_m},
                    {"z", s.center_m.z()},  {"in_production", s.in_production}, {"score", s.score}};
    features.push_back(std::move(f));
  }
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  out << json << "\n";
  if (!out.flush()) throw std::runtime_error(path + ": write failed");
  write_geojson(std::filesystem::path(path).replace_extension(".geojson").string(), features, "pick_slots");
}

}  // namespace semmap
