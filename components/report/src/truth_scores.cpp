#include "semmap/report/truth_scores.hpp"

#include <cmath>

#include "semmap/sim/outputs.hpp"

namespace semmap::report {
namespace {

// The height band of the truth maps: the occupancy component's defaults (docs/methods/occupancy.md).
constexpr double kBandMin_m = 0.1;
constexpr double kBandMax_m = 2.0;

PickSlot slot_in_world(PickSlot slot, const Eigen::Isometry2d& T_world_map) {
  const Eigen::Vector2d xy = T_world_map * slot.center_m.head<2>();
  slot.center_m.x() = xy.x();
  slot.center_m.y() = xy.y();
  slot.yaw_rad += std::atan2(T_world_map.linear()(1, 0), T_world_map.linear()(0, 0));
  return slot;
}

// Whether a cell within radius_m of p_world is known (free or occupied) in the grid.
bool near_known_cell(const OccupancyGrid& grid, const Eigen::Vector2d& p_world, double radius_m) {
  const double c = std::cos(grid.origin_yaw_rad), s = std::sin(grid.origin_yaw_rad);
  const double dx = p_world.x() - grid.origin_x_m, dy = p_world.y() - grid.origin_y_m;
  const double u = (c * dx + s * dy) / grid.resolution_m, v = (-s * dx + c * dy) / grid.resolution_m;
  const int reach = static_cast<int>(std::ceil(radius_m / grid.resolution_m));
  const int cx = static_cast<int>(std::floor(u)), cy = static_cast<int>(std::floor(v));
  if (cx < -reach || cy < -reach || cx >= grid.width + reach || cy >= grid.height + reach) return false;
  for (int y = cy - reach; y <= cy + reach; ++y) {
    for (int x = cx - reach; x <= cx + reach; ++x) {
      if (!grid.contains(x, y) || grid.at(x, y) == OccupancyGrid::kUnknown) continue;
      const double ex = (x + 0.5 - u) * grid.resolution_m, ey = (y + 0.5 - v) * grid.resolution_m;
      if (ex * ex + ey * ey <= radius_m * radius_m) return true;
    }
  }
  return false;
}

}  // namespace

OccupancyGrid grid_in_world(const OccupancyGrid& grid, const Eigen::Isometry2d& T_world_map) {
  OccupancyGrid moved = grid;
  const Eigen::Vector2d origin = T_world_map * Eigen::Vector2d(grid.origin_x_m, grid.origin_y_m);
  moved.origin_x_m = origin.x();
  moved.origin_y_m = origin.y();
  moved.origin_yaw_rad = grid.origin_yaw_rad + std::atan2(T_world_map.linear()(1, 0), T_world_map.linear()(0, 0));
  return moved;
}

TruthScores score_against_world(const SemanticMap& map, const sim::BuiltWorld& world,
                                const Eigen::Isometry2d& T_world_map) {
  TruthScores scores;
  if (map.pick_slots) {
    std::vector<PickSlot> detected;
    for (const PickSlot& slot : *map.pick_slots) detected.push_back(slot_in_world(slot, T_world_map));
    scores.pick_slots = shelves::evaluate_slots(detected, world.pick_slots);
    if (map.occupancy) {
      const OccupancyGrid occupancy_world = grid_in_world(*map.occupancy, T_world_map);
      std::vector<PickSlot> seen;
      for (const PickSlot& slot : world.pick_slots) {
        if (near_known_cell(occupancy_world, slot.center_m.head<2>(), kSeenSlotRadius_m)) seen.push_back(slot);
      }
      scores.seen_truth_slots = seen.size();
      scores.pick_slots_seen = shelves::evaluate_slots(detected, seen);
    }
  }
  const double resolution_m = map.occupancy ? map.occupancy->resolution_m : 0.05;
  const auto truth = [&](sim::TrueLayer layer) {
    return sim::true_occupancy(world, resolution_m, kBandMin_m, kBandMax_m, layer);
  };
  const bool declutter_inputs_match = map.occupancy && map.decluttered &&
                                      map.occupancy_version == map.decluttered_input_version;
  if (!declutter_inputs_match && !map.storage) return scores;
  const OccupancyGrid structure = truth(sim::TrueLayer::kStructure);
  const OccupancyGrid rack_goods = truth(sim::TrueLayer::kRackGoods);
  const OccupancyGrid clutter = truth(sim::TrueLayer::kClutter);
  if (declutter_inputs_match) {
    scores.declutter = declutter::evaluate_declutter(grid_in_world(*map.occupancy, T_world_map),
                                                     grid_in_world(*map.decluttered, T_world_map), structure,
                                                     rack_goods, clutter);
  }
  if (map.storage) {
    OccupancyGrid mask = map.storage->grid;
    mask.cells.assign(map.storage->storage.size(), OccupancyGrid::kFree);
    for (std::size_t i = 0; i < mask.cells.size(); ++i) {
      if (map.storage->storage[i] != 0) mask.cells[i] = OccupancyGrid::kOccupied;
    }
    scores.storage = storage::evaluate_storage(grid_in_world(mask, T_world_map), truth(sim::TrueLayer::kAll),
                                               structure, rack_goods, clutter, {});
  }
  return scores;
}

}  // namespace semmap::report
