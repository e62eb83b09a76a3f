#pragma once
// Temporary pallet storage (seed §5): places that are free in the decluttered map, leave room for a
// pallet with clearance from structure, and are not where people usually walk (outside the
// busiest share of the traversable area by the flow map's intensity p). Pick-slots, when given,
// keep the aisle in front of them clear.
//
// Method, on the decluttered grid's cells:
//   blocked  = occupied (>= 65) or unknown cells, busy cells, each pick-slot's footprint grown
//              by slot_access_m on every side (the aisle a forklift picks from, and its mouth past
//              the rack's end), and aisles and corridors: free floor narrower than
//              open_floor_width_m (outside the opening of the free space by a disc of half that
//              width);
//   busy     = traversable cells whose flow intensity is > 0 and within the top busy_share of the
//              traversable area (the seed forbids the top 10 % most visited locations);
//   centres  = free cells at least clearance_m + pallet half-diagonal from every blocked cell, and
//              path_clearance_m + pallet half-diagonal from every path a robot drove: a pallet fits
//              there in any orientation with clearance_m around it and keeps off the robots' way;
//   storage  = the centres grown by the pallet half-diagonal (the floor those pallets cover),
//              split into 8-connected regions; regions smaller than min_region_area_m2 are dropped;
//   never blocks: before the split into regions, the storage floor is cut into tiles of
//              reachability_tile_m, taken from the largest connected piece down; a tile that would
//              split the floor a robot of robot_radius_m can reach (reachability.hpp) is left free.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/options.hpp"
#include "semmap/core/resource_limits.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/flow/cliff_map.hpp"

namespace semmap::storage {

struct StorageOptions {
  double pallet_length_m = 1.2;     // EUR pallet
  double pallet_width_m = 0.8;
  double clearance_m = 0.5;         // free floor kept around a stored pallet (structure, people, aisles)
  double busy_share = 0.10;         // share of the traversable area, by flow intensity, that is forbidden
  double slot_access_m = 2.0;       // aisle kept clear in front of a pick-slot
  double min_region_area_m2 = 2.0;  // smaller regions are dropped (a pallet with its turning room)
  // Free floor narrower than this is an aisle or corridor, for traffic: a counterbalance forklift
  // works in 3.5-4 m; 0 turns the rule off.
  double open_floor_width_m = 4.0;
  double path_clearance_m = 1.0;    // floor kept free either side of a path a robot drove
  double robot_radius_m = 0.5;      // the reachability check's disc robot
  double min_cut_off_area_m2 = 1.0;  // a smaller pocket behind a pallet does not count as cut off
  double reachability_tile_m = 4.0;  // storage is checked and left free in tiles this size

  std::optional<OptionError> Validate() const;
  double pallet_half_diagonal_m() const;
};

// One location of a flow map: its centre, its cell's edge, and its intensity p (the share of all
// person observations made there; seed §5).
struct FlowIntensity {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  double intensity = 0.0;
};

struct FlowInput {
  double cell_m = 1.0;                   // edge of the flow map's square cells
  std::vector<FlowIntensity> locations;
};

// A CLiFF-map's locations with their p; the cell is the map's lattice step (1 m when unknown).
FlowInput flow_input(const flow::CliffMap& cliff);

struct StorageRegion {
  int id = 0;                            // 1-based, largest region first
  std::vector<Eigen::Vector2d> polygon_m;  // outer boundary, counter-clockwise, map frame
  double area_m2 = 0.0;
  Eigen::Vector2d centroid_m = Eigen::Vector2d::Zero();
  int cells = 0;
};

enum class StorageStatus {
  kOk,
  kNoTraversableCells,  // the map has no free cell
};

struct StorageResult {
  StorageStatus status = StorageStatus::kOk;
  OccupancyGrid grid;                  // the input geometry; cells not used
  std::vector<std::uint8_t> storage;   // per cell: 1 where storage is suggested (row-major, as grid.cells)
  std::vector<std::uint8_t> busy;      // per cell: 1 where people are too frequent
  std::vector<StorageRegion> regions;
  std::vector<Eigen::Vector2d> busy_locations_m;  // flow locations in the busy share (red crosses)
  bool used_flow = false;
  double busy_intensity_threshold = 0.0;  // lowest intensity counted as busy (0 without flow)
  double traversable_area_m2 = 0.0;
  double busy_area_m2 = 0.0;
  double storage_area_m2 = 0.0;
  double path_area_m2 = 0.0;           // free floor within path_clearance_m of a driven path
  double corridor_area_m2 = 0.0;       // free floor narrower than open_floor_width_m
  std::size_t tiles_dropped_for_reachability = 0;  // left free: they would cut floor off
  double reachable_area_m2 = 0.0;      // where the robot's centre can stand, before any storage
  double reachable_with_storage_m2 = 0.0;  // ... with every suggested region occupied
  std::vector<std::string> notes;      // what the user should know (e.g. "no flow data")
};

// A path a robot drove (its poses' positions, map frame, in order).
using RobotPath = std::vector<Eigen::Vector2d>;

// flow: nullopt to use traversability alone (said in the notes). robot_paths: the robots' driven
// paths (none: said in the notes). Throws std::invalid_argument for invalid options, an
// inconsistent grid (OccupancyGrid::Validate), or a grid of more than limits.max_grid_cells cells
// (the distance transforms and labels take ~30 bytes a cell).
StorageResult find_storage(const OccupancyGrid& decluttered, const std::optional<FlowInput>& flow,
                           const std::vector<PickSlot>& pick_slots, const StorageOptions& options = {},
                           const ResourceLimits& limits = default_resource_limits(),
                           const std::vector<RobotPath>& robot_paths = {});

}  // namespace semmap::storage
