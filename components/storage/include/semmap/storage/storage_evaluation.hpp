#pragma once
// Storage suggestions against a simulated warehouse's truth (`semmap simulate`'s ground_truth/ and
// people/tracks.csv): does suggested storage stay off racks and walls, off the floor where the
// simulated people walked, and how much of it is truly free and quiet. Both in the truth's map
// frame (run `semmap occupancy --align-to` on a semmap map first).

#include <cstddef>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/storage/reachability.hpp"

namespace semmap::storage {

struct StorageEvaluation {
  std::size_t storage_cells = 0;
  std::size_t on_structure = 0;     // on racks or walls: truth structure or rack goods occupied
  std::size_t on_clutter = 0;       // truth clutter occupied (floor pallets, trucks, ...): allowed, reported
  std::size_t on_flow = 0;          // within flow_halfwidth_m of where a person was
  std::size_t unknown_in_truth = 0; // outside every hall
  std::size_t free_and_quiet = 0;   // free in the truth map, no structure or clutter, off every flow
  double cell_area_m2 = 0.0;
  double min_distance_to_flow_m = 0.0;       // storage cell centre to the nearest cell a person was in; inf without people
  double min_distance_to_structure_m = 0.0;  // to the nearest rack or wall cell's centre; inf without any
  double free_and_quiet_share() const {
    return storage_cells ? static_cast<double>(free_and_quiet) / static_cast<double>(storage_cells) : 0.0;
  }
};

// storage: cells >= 65 are storage (storage_mask.yaml). truth_map, structure, rack_goods, clutter:
// the simulator's map.yaml, structure.yaml, rack_goods.yaml and clutter.yaml (each sampled in its
// own geometry). people_m: every true position of every walker (people/tracks.csv).
StorageEvaluation evaluate_storage(const OccupancyGrid& storage, const OccupancyGrid& truth_map,
                                   const OccupancyGrid& structure, const OccupancyGrid& rack_goods,
                                   const OccupancyGrid& clutter,
                                   const std::vector<Eigen::Vector2d>& people_m, double flow_halfwidth_m = 0.5);

// Whether storage blocks the robots: storage near the paths they drove, and floor it cuts off.
struct StorageBlockingEvaluation {
  double near_path_m2 = 0.0;        // storage within path_distance_m of a driven path
  ReachabilityChange reachability;  // on the truth map, the storage cells as obstacles
};

// storage: cells >= 65 are storage, in the truth's frame. truth_map: the simulator's map.yaml.
// paths: the robots' true positions in order (poses.tum). Throws std::invalid_argument for a
// negative or non-finite distance or radius.
StorageBlockingEvaluation evaluate_storage_blocking(const OccupancyGrid& storage, const OccupancyGrid& truth_map,
                                                    const std::vector<std::vector<Eigen::Vector2d>>& paths,
                                                    double path_distance_m, double robot_radius_m, double min_part_m2 = 1.0);

}  // namespace semmap::storage
