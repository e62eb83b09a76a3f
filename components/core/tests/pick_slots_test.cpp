#include "semmap/core/pick_slots.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <unistd.h>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "semmap/core/io_error.hpp"

namespace semmap {
namespace {

namespace fs = std::filesystem;

std::vector<PickSlot> two_slots() {
  PickSlot a;
  a.id = "A-left-00-0";
  a.rack = "A";
  a.side = "left";
  a.center_m = {1.25, -3.5, 0.0};
  a.yaw_rad = 0.1;
  PickSlot b;
  b.id = "B-right-02-1";
  b.rack = "B";
  b.side = "right";
  b.center_m = {0.1 + 0.2, 7.0 / 3.0, 0.05};  // numbers that need all 17 digits
  b.yaw_rad = -M_PI / 2;
  b.along_m = 1.0;
  b.depth_m = 1.0;
  b.in_production = false;
  b.score = 0.625;
  return {a, b};
}

std::string parse_error_of(const std::string& text) {
  try {
    parse_pick_slots(text, "slots.json");
  } catch (const ParseError& e) {
    return e.what();
  }
  return "no error";
}

// Two valid slots, "first" and "s", the second with `key` replaced by `value` (or removed, when
// value is empty).
std::string slot_with(const std::string& key, const std::string& value) {
  const nlohmann::json good = nlohmann::json::parse(
      R"({"id": "s", "rack": "A", "side": "left", "x": 1, "y": 2, "z": 0, "yaw": 0, "along": 0.8,
          "depth": 1.2, "in_production": true, "score": 1})");
  nlohmann::json first = good, second = good;
  first["id"] = "first";
  if (value.empty()) {
    second.erase(key);
  } else {
    second[key] = nlohmann::json::parse(value);
  }
  return nlohmann::json({{"frame", "map"}, {"pick_slots", nlohmann::json::array({first, second})}}).dump();
}

TEST(PickSlots, WritesTheSimulatorsFormat) {
  const nlohmann::json j = nlohmann::json::parse(pick_slots_json(two_slots()));
  EXPECT_EQ(j.at("frame"), "map");
  EXPECT_EQ(j.at("units"), nlohmann::json({{"length", "m"}, {"angle", "rad"}}));
  ASSERT_EQ(j.at("pick_slots").size(), 2u);
  const nlohmann::json& b = j.at("pick_slots").at(1);
  EXPECT_EQ(b.size(), 11u);
  EXPECT_EQ(b.at("id"), "B-right-02-1");
  EXPECT_EQ(b.at("in_production"), false);
  EXPECT_EQ(b.at("along").get<double>(), 1.0);
  // The exact text shape: one-space indentation, sorted keys.
  EXPECT_EQ(pick_slots_json({}), "{\n \"frame\": \"map\",\n \"pick_slots\": [],\n \"units\": {\n  \"angle\": \"rad\",\n"
                                 "  \"length\": \"m\"\n }\n}");
}

TEST(PickSlots, RoundTripsExactly) {
  const std::vector<PickSlot> slots = two_slots();
  const std::vector<PickSlot> back = parse_pick_slots(pick_slots_json(slots), "mem");
  ASSERT_EQ(back.size(), slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) {
    EXPECT_EQ(back[i].id, slots[i].id);
    EXPECT_EQ(back[i].rack, slots[i].rack);
    EXPECT_EQ(back[i].side, slots[i].side);
    EXPECT_EQ(back[i].center_m, slots[i].center_m);
    EXPECT_EQ(back[i].yaw_rad, slots[i].yaw_rad);
    EXPECT_EQ(back[i].along_m, slots[i].along_m);
    EXPECT_EQ(back[i].depth_m, slots[i].depth_m);
    EXPECT_EQ(back[i].in_production, slots[i].in_production);
    EXPECT_EQ(back[i].score, slots[i].score);
  }
  PickSlot bad;
  bad.yaw_rad = std::nan("");
  EXPECT_THROW(pick_slots_json({bad}), std::invalid_argument);
}

TEST(PickSlots, WritesTheJsonAndAGeoJsonFootprintLayerBesideIt) {
  const fs::path dir = fs::temp_directory_path() / ("semmap_pick_slots_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<PickSlot> slots = two_slots();
  write_pick_slots((dir / "slots.json").string(), slots);
  const std::vector<PickSlot> back = read_pick_slots((dir / "slots.json").string());
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].center_m, slots[1].center_m);

  std::ifstream in(dir / "slots.geojson");
  ASSERT_TRUE(in.good());
  const nlohmann::json geo = nlohmann::json::parse(in);
  EXPECT_EQ(geo.at("name"), "pick_slots");
  ASSERT_EQ(geo.at("features").size(), 2u);
  const nlohmann::json& a = geo.at("features").at(0);
  EXPECT_EQ(a.at("geometry").at("type"), "Polygon");
  EXPECT_EQ(a.at("properties").at("id"), "A-left-00-0");
  EXPECT_EQ(a.at("properties").at("in_production"), true);
  // The ring: 4 corners + the first again, each half the diagonal of 0.8 x 1.2 from the centre,
  // and the 0.8 m sides along yaw.
  const nlohmann::json& ring = a.at("geometry").at("coordinates").at(0);
  ASSERT_EQ(ring.size(), 5u);
  const Eigen::Vector2d c(1.25, -3.5);
  for (int i = 0; i < 4; ++i) {
    const Eigen::Vector2d p(ring[i][0].get<double>(), ring[i][1].get<double>());
    EXPECT_NEAR((p - c).norm(), std::hypot(0.4, 0.6), 1e-12);
  }
  const Eigen::Vector2d p0(ring[0][0].get<double>(), ring[0][1].get<double>());
  const Eigen::Vector2d p1(ring[1][0].get<double>(), ring[1][1].get<double>());
  EXPECT_NEAR((p1 - p0).norm(), 0.8, 1e-12);
  EXPECT_NEAR(std::atan2(p1.y() - p0.y(), p1.x() - p0.x()), 0.1, 1e-12);
  fs::remove_all(dir);
}

TEST(PickSlots, StrictReadingNamesTheFileTheSlotAndTheKey) {
  EXPECT_EQ(parse_error_of(slot_with("x", "")), "slots.json: pick_slots[1].x: missing key");
  EXPECT_EQ(parse_error_of(slot_with("y", "\"2\"")), "slots.json: pick_slots[1].y: must be a number (got \"2\")");
  EXPECT_EQ(parse_error_of(slot_with("id", "7")), "slots.json: pick_slots[1].id: must be a string (got 7)");
  EXPECT_EQ(parse_error_of(slot_with("in_production", "1")),
            "slots.json: pick_slots[1].in_production: must be true or false (got 1)");
  // JSON has no infinity; a number too large for a double is refused by the parser itself.
  EXPECT_EQ(parse_error_of(R"({"frame": "map", "pick_slots": [{"x": 1e999}]})").rfind("slots.json: not valid JSON: ", 0), 0u);
  EXPECT_EQ(parse_error_of(slot_with("along", "0")), "slots.json: pick_slots[1].along: must be > 0");
  EXPECT_EQ(parse_error_of(slot_with("id", "\"first\"")), "slots.json: pick_slots[1].id: duplicate id \"first\"");
  EXPECT_EQ(parse_error_of(R"({"frame": "odom", "pick_slots": []})"), "slots.json: frame: must be \"map\" (got \"odom\")");
  EXPECT_EQ(parse_error_of(R"({"pick_slots": []})"), "slots.json: frame: missing key");
  EXPECT_EQ(parse_error_of(R"({"frame": "map"})"), "slots.json: pick_slots: missing key");
  EXPECT_EQ(parse_error_of(R"({"frame": "map", "pick_slots": [3]})"), "slots.json: pick_slots[0]: must be an object");
  EXPECT_EQ(parse_error_of("[]"), "slots.json: must be a JSON object with \"frame\" and \"pick_slots\"");
  EXPECT_EQ(parse_error_of("{\"frame\": ").rfind("slots.json: not valid JSON: ", 0), 0u);
  EXPECT_EQ(parse_error_of(slot_with("score", "0.5")), "no error");
  try {
    read_pick_slots("/nonexistent/slots.json");
    ADD_FAILURE() << "no error";
  } catch (const ParseError& e) {
    EXPECT_EQ(std::string(e.what()), "/nonexistent/slots.json: cannot open the file: No such file or directory");
  }
}

}  // namespace
}  // namespace semmap
