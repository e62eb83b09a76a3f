#pragma once
// Storage suggestions against a simulated warehouse's truth (ground_truth/ of `semmap simulate`):
// does suggested storage stay off racks and walls (structure.yaml), off the people's walking flows
// (people_flows.json), and how much of it is truly free and quiet. Both in the truth's map frame
// (run `semmap occupancy --align-to` on a semmap map first).

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/occupancy_grid.hpp"

namespace semmap::storage {

using Polyline = std::vector<Eigen::Vector2d>;

struct StorageEvaluation {
  std::size_t storage_cells = 0;
  std::size_t on_structure = 0;     // truth structure occupied (racks, walls)
  std::size_t on_clutter = 0;       // truth clutter occupied (floor pallets, trucks, ...): allowed, reported
  std::size_t on_flow = 0;          // within flow_halfwidth_m of a walking flow's path
  std::size_t unknown_in_truth = 0; // outside every hall
  std::size_t free_and_quiet = 0;   // free in the truth map, no structure or clutter, off every flow
  double cell_area_m2 = 0.0;
  double min_distance_to_flow_m = 0.0;       // from a storage cell's centre to the nearest path; inf without flows
  double min_distance_to_structure_m = 0.0;  // to the nearest truth structure cell's centre; inf without any
  double free_and_quiet_share() const {
    return storage_cells ? static_cast<double>(free_and_quiet) / static_cast<double>(storage_cells) : 0.0;
  }
};

// storage: cells >= 65 are storage (storage_mask.yaml). truth_map, structure, clutter: the
// simulator's map.yaml, structure.yaml and clutter.yaml. flows: each flow's path.
StorageEvaluation evaluate_storage(const OccupancyGrid& storage, const OccupancyGrid& truth_map,
                                   const OccupancyGrid& structure, const OccupancyGrid& clutter,
                                   const std::vector<Polyline>& flows_m, double flow_halfwidth_m = 0.5);

// Distance from p to the polyline (a single point when it has one).
double distance_to_polyline(const Eigen::Vector2d& p, const Polyline& line);

}  // namespace semmap::storage
