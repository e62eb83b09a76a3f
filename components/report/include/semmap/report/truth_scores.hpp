#pragma once
// A semantic map scored against a simulated world's truth, in the world's frame: pick-slots
// (precision, recall, F1), decluttering (structure kept, clutter removed) and storage (how much
// lies on racks or walls, how much on truly free floor). The layers a map lacks get no score.

#include <optional>

#include <Eigen/Geometry>

#include "semmap/declutter/declutter_evaluation.hpp"
#include "semmap/report/semantic_map.hpp"
#include "semmap/shelves/slot_evaluation.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/storage/storage_evaluation.hpp"

namespace semmap::report {

struct TruthScores {
  std::optional<shelves::SlotEvaluation> pick_slots;       // against every slot of the world
  // Against the slots the map has seen: those within kSeenSlotRadius_m of a cell the occupancy map
  // knows (a short run maps part of a warehouse; its detector cannot find the rest).
  std::optional<shelves::SlotEvaluation> pick_slots_seen;
  std::size_t seen_truth_slots = 0;
  std::optional<declutter::DeclutterEvaluation> declutter;
  std::optional<storage::StorageEvaluation> storage;  // walkers not checked: their tracks are not on DDS
};

// A slot's centre lies 0.6 m (half a pallet depth) behind the rack face the lidar sees.
inline constexpr double kSeenSlotRadius_m = 1.0;

// T_world_map: the map frame in the world's (identity when the map was built in the world frame,
// as the fleet map is when the robots' frames are given in the world's). The truth maps are made at
// the map's own resolution.
TruthScores score_against_world(const SemanticMap& map, const sim::BuiltWorld& world,
                                const Eigen::Isometry2d& T_world_map);

// A copy of the grid with its origin moved into the world frame.
OccupancyGrid grid_in_world(const OccupancyGrid& grid, const Eigen::Isometry2d& T_world_map);

}  // namespace semmap::report
