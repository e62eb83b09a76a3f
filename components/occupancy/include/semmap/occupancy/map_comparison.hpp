#pragma once
// How well a 2D map agrees with a reference map (the simulator's true map), cell by cell: each
// cell the estimate knows (free or occupied) is compared with what the reference says of the same
// area, sampled at the four points a quarter cell from its centre (a finer reference, e.g. 5 cm
// under 10 cm cells, is sampled at its own cell centres rather than on its cell boundaries):
// occupied if a sample is, unknown if a sample is (not compared), free otherwise.

#include <cstddef>

#include "semmap/core/occupancy_grid.hpp"

namespace semmap::occupancy {

struct MapAgreement {
  std::size_t compared = 0;          // known in both
  std::size_t agree = 0;
  std::size_t free_as_occupied = 0;  // estimate occupied, reference free
  std::size_t occupied_as_free = 0;  // estimate free, reference occupied
  std::size_t unknown_in_reference = 0;  // known in the estimate, unknown (or outside) in the reference
  // Disagreements where the reference has the estimate's label within one estimate cell of the
  // centre: a wall face on a cell boundary, which sensor noise puts on both sides of it.
  std::size_t off_by_one_cell = 0;
  double accuracy() const { return compared ? static_cast<double>(agree) / static_cast<double>(compared) : 0.0; }
  double accuracy_within_one_cell() const {
    return compared ? static_cast<double>(agree + off_by_one_cell) / static_cast<double>(compared) : 0.0;
  }
};

// Both grids in the same frame. Occupied means a value >= 65 (map_server's occupied_thresh).
MapAgreement compare_maps(const OccupancyGrid& estimate, const OccupancyGrid& reference);

// What the reference says of the estimate's cell (x, y), by the sampling above: -1 unknown,
// 0 free, 100 occupied.
std::int8_t reference_label(const OccupancyGrid& estimate, int x, int y, const OccupancyGrid& reference);

}  // namespace semmap::occupancy
