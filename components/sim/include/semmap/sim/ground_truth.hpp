#pragma once
// What a world is made of once built: the boxes the lidar sees and the ground truth semmap is
// measured against (racks as oriented boxes, poles, pick-slots).

#include <cstddef>
#include <string>
#include <vector>

#include "semmap/core/pick_slots.hpp"
#include "semmap/sim/box.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::sim {

// One pallet place at floor level on one accessible side of a rack: the core type, shared with
// shelf detection so that both write one format (core/pick_slots.hpp).
using PickSlot = semmap::PickSlot;

// A rack as an oriented box on the floor.
struct RackBox {
  std::string name;
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double length_m = 0.0;     // along yaw
  double depth_m = 0.0;      // across
  double height_m = 0.0;
  bool double_sided = true;
  bool in_production = true;
};

struct BuiltWorld {
  World world;
  std::vector<Box> boxes;          // everything static the lidar can hit: walls and racks, then structures
  // boxes[structure_boxes_begin + i] is world.structures[i] (the traversability truth tells
  // clutter from walls and racks by it).
  std::size_t structure_boxes_begin = 0;
  std::vector<RackBox> racks;
  std::vector<Eigen::Vector2d> poles_m;  // centres of every rack pole
  std::vector<PickSlot> pick_slots;
};

// Builds boxes and ground truth; pallet placement is drawn from world.seed, so it is repeatable.
BuiltWorld build_world(const World& world);

// The rack's local frame: u along the long axis from its origin, v to the left.
Eigen::Vector2d rack_to_map(const RackLane& rack, double u_m, double v_m);

// Slots per bay per accessible side: floor((pole spacing - pole width) / pallet width).
int slots_per_bay(const RackLane& rack, const PalletSize& pallet);

}  // namespace semmap::sim
