#include <cmath>
#include <map>
#include <sys/stat.h>
#include <unistd.h>
#include <filesystem>

#include <gtest/gtest.h>

#include "semmap/core/config.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/places.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::sim {
namespace {

std::string world_path(const std::string& name) { return std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + name; }

std::map<std::string, int> slots_by_production(const BuiltWorld& built) {
  std::map<std::string, int> counts;
  for (const PickSlot& s : built.pick_slots) counts[s.in_production ? "production" : "unused"]++;
  return counts;
}

TEST(Worlds, OrklaLikeHas105ProductionAnd10UnusedSlots) {
  const BuiltWorld built = build_world(read_world(world_path("orkla_like.yaml")));
  const auto counts = slots_by_production(built);
  EXPECT_EQ(counts.at("production"), 105);
  EXPECT_EQ(counts.at("unused"), 10);
  EXPECT_EQ(built.racks.size(), 6u);
}

TEST(Worlds, ShippedWorldsHaveTheirSlotCountsAndClearRoutes) {
  const std::map<std::string, int> expected_slots = {{"orkla_like.yaml", 115}, {"coop_like.yaml", 552}, {"two_halls.yaml", 240}};
  for (const auto& [name, slots] : expected_slots) {
    const BuiltWorld built = build_world(read_world(world_path(name)));
    EXPECT_EQ(static_cast<int>(built.pick_slots.size()), slots) << name;
    // The robot never drives within 0.3 m of anything it could hit (at sensor height or below).
    const auto& route = built.world.route_m;
    for (std::size_t i = 1; i < route.size(); ++i) {
      for (double f = 0; f <= 1.0; f += 0.02) {
        const Eigen::Vector2d p = route[i - 1] + (route[i] - route[i - 1]) * f;
        for (const Box& box : built.boxes) {
          if (box.center_m.z() - box.half_size_m.z() > 1.3) continue;  // above the robot
          const Eigen::Vector2d d = p - box.center_m.head<2>();
          const double u = std::cos(box.yaw_rad) * d.x() + std::sin(box.yaw_rad) * d.y();
          const double v = -std::sin(box.yaw_rad) * d.x() + std::cos(box.yaw_rad) * d.y();
          ASSERT_FALSE(std::abs(u) < box.half_size_m.x() + 0.3 && std::abs(v) < box.half_size_m.y() + 0.3)
              << name << ": route point (" << p.x() << ", " << p.y() << ") within 0.3 m of a box at ("
              << box.center_m.x() << ", " << box.center_m.y() << ")";
        }
      }
    }
  }
}

TEST(Worlds, SlotsFollowTheBayRule) {
  // One double rack of 2 bays, 3 m poles of 0.1 m: floor(2.9 / 0.8) = 3 slots per bay and side.
  const World world = read_world(config::Node::from_string(
      "name: t\nhalls: [{name: h, min_m: [0, 0], max_m: [20, 20]}]\n"
      "racks: [{name: R, origin_m: [2, 10], bays: 2, kind: double}]\nroute_m: [1, 1, 2, 2]\n", "t.yaml"));
  const BuiltWorld built = build_world(world);
  ASSERT_EQ(built.pick_slots.size(), 12u);
  const RackLane& rack = world.racks[0];
  const double face = rack.depth_m() / 2;  // 1.35 m from the centreline
  for (const PickSlot& slot : built.pick_slots) {
    const double v = slot.center_m.y() - 10.0;
    // Centred half a pallet depth in from the aisle face.
    EXPECT_NEAR(std::abs(v), face - 0.6, 1e-9) << slot.id;
    EXPECT_EQ(slot.side, v > 0 ? "left" : "right");
    EXPECT_DOUBLE_EQ(slot.yaw_rad, 0.0);
  }
  // Evenly spaced in the bay: free span 0.05..2.95 m from the first pole, three slots of 0.9667 m.
  std::vector<double> first_bay_left;
  for (const PickSlot& slot : built.pick_slots) {
    if (slot.bay == 0 && slot.side == "left") first_bay_left.push_back(slot.center_m.x() - 2.0);
  }
  ASSERT_EQ(first_bay_left.size(), 3u);
  EXPECT_NEAR(first_bay_left[0], 0.05 + 2.9 / 6, 1e-9);
  EXPECT_NEAR(first_bay_left[1], 1.5, 1e-9);
  EXPECT_NEAR(first_bay_left[2], 2.95 - 2.9 / 6, 1e-9);
  // Poles: 3 per face line and 2 lines per side (face and back), 2 sides.
  EXPECT_EQ(built.poles_m.size(), 12u);
}

TEST(Worlds, BadWorldFilesNameTheKey) {
  auto error = [](const std::string& yaml) {
    try {
      read_world(config::Node::from_string(yaml, "w.yaml"));
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  const std::string hall = "name: t\nhalls: [{name: h, min_m: [0, 0], max_m: [20, 20]}]\nroute_m: [1, 1, 2, 2]\n";
  EXPECT_EQ(error(hall + "racks: [{name: R, origin_m: [2, 10], bays: 2, pole_spacing_m: 0.8}]\n"),
            "w.yaml:4: racks[0].pole_spacing_m: a bay must fit one pallet: pole_spacing_m - pole_width_m >= 0.800000 m");
  EXPECT_EQ(error(hall + "structures: [{kind: tree, center_m: [1, 1], size_m: [1, 1, 1]}]\n"),
            "w.yaml:4: structures[0].kind: unknown structure kind 'tree' (pole_like, clutter, wall, floor_pallet, "
            "truck, conveyor, wrapper)");
  EXPECT_EQ(error("name: t\nhalls: [{name: h, min_m: [0, 0], max_m: [20, 20]}]\nroute_m: [1, 1]\n"),
            "w.yaml:3: route_m: expected a flat list [x0, y0, x1, y1, ...] of at least 2 points");
  // Issue 18: 2e9 walkers was a bad_alloc.
  EXPECT_EQ(error(hall + "people:\n  count: 2000000000\n  flows: [{path_m: [1, 1, 2, 2]}]\n"),
            "w.yaml:5: people.count: must be in [0, 100000] (got 2000000000)");
}

TEST(Worlds, AWorldFileThatIsAFifoIsRefusedNamingIt) {
  const std::string dir = ::testing::TempDir() + "/semmap_world_fifo_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  const std::string path = dir + "/w.yaml";
  ASSERT_EQ(::mkfifo(path.c_str(), 0600), 0);
  try {
    read_world(path);
    ADD_FAILURE() << "read a fifo";
  } catch (const std::exception& e) {
    EXPECT_EQ(std::string(e.what()).rfind(path + ": not a regular file", 0), 0u) << e.what();
  }
  std::filesystem::remove_all(dir);
}

TEST(Places, AisleBorderAndOutside) {
  const World world = read_world(config::Node::from_string(
      "name: t\nhalls: [{name: h, min_m: [0, 0], max_m: [40, 40]}]\n"
      "regions: [{name: west, min_m: [0, 0], max_m: [20, 40]}]\n"
      "racks: [{name: R, origin_m: [5, 10], bays: 4, kind: double}]\nroute_m: [1, 1, 2, 2]\n", "t.yaml"));
  const BuiltWorld built = build_world(world);
  EXPECT_EQ(place_label(built, {10, 12.5}).aisle, "in_aisle");   // 1.15 m beside the left face
  EXPECT_EQ(place_label(built, {10, 12.5}).region, "west");
  EXPECT_EQ(place_label(built, {18.5, 11}).aisle, "border");     // 1.5 m past the rack's end
  EXPECT_EQ(place_label(built, {30, 30}).aisle, "out_of_aisle");
  EXPECT_EQ(place_label(built, {30, 30}).region, "");
}

}  // namespace
}  // namespace semmap::sim
