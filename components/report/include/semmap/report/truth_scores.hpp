#pragma once
// A semantic map scored against a simulated world's truth, in the world's frame: pick-slots
// (precision, recall, F1), decluttering (structure kept, clutter removed) and storage (how much
// lies on racks or walls, how much on truly free floor, how much near the robots' own path and what
// floor it cuts off), flow (does the strongest direction follow the world's people flows) and
// places (adjusted Rand index against the simulator's place labels). The layers a map lacks get no
// score.

#include <optional>

#include <Eigen/Geometry>

#include "semmap/declutter/declutter_evaluation.hpp"
#include "semmap/report/semantic_map.hpp"
#include "semmap/shelves/slot_evaluation.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/storage/storage_evaluation.hpp"

namespace semmap::report {

// Places against the simulator's labels (sim::place_label) at each scan's position: the keyframe
// pose of its stamp (nearest within kPlaceStampTolerance_s, in the world frame). A scan no keyframe
// places, or two robots' keyframes place apart at one stamp, is not scored.
struct PlacesAgreement {
  std::size_t scored = 0, unplaced = 0;
  int categories = 0;                          // among the scored scans
  int aisle_labels = 0, region_labels = 0;     // distinct labels among them
  double ari_aisle = 0.0, ari_region = 0.0;    // adjusted Rand index of the published categories
};
inline constexpr double kPlaceStampTolerance_s = 0.5;

// Flow against the world's people flows: of the CLiFF locations with a motion component within
// kFlowPathDistance_m of a flow's path, the share whose strongest component heads along the path
// within kFlowAngleTolerance_deg, either way (walkers go along a flow and back).
struct FlowAgreement {
  std::size_t on_flows = 0, along = 0;
  double share() const { return on_flows ? static_cast<double>(along) / static_cast<double>(on_flows) : 0.0; }
};
inline constexpr double kFlowPathDistance_m = 1.0;
inline constexpr double kFlowAngleTolerance_deg = 30.0;

// Storage near the robots' paths: the keyframe positions in the world frame, one path per robot
// (storage::robot_paths).
inline constexpr double kStorageNearPath_m = 1.0;
inline constexpr double kStorageRobotRadius_m = 0.5;

struct TruthScores {
  std::optional<shelves::SlotEvaluation> pick_slots;       // against every slot of the world
  // Against the slots the map has seen: those within kSeenSlotRadius_m of a cell the occupancy map
  // knows (a short run maps part of a warehouse; its detector cannot find the rest).
  std::optional<shelves::SlotEvaluation> pick_slots_seen;
  std::size_t seen_truth_slots = 0;
  std::optional<declutter::DeclutterEvaluation> declutter;
  std::optional<storage::StorageEvaluation> storage;  // walkers not checked: their tracks are not on DDS
  std::optional<storage::StorageBlockingEvaluation> storage_blocking;  // with keyframe poses
  std::optional<FlowAgreement> flow;      // when the world has people flows
  std::optional<PlacesAgreement> places;  // when some scan could be placed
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
