#pragma once
// Whether new obstacles (suggested pallets) cut a robot off from floor it could reach before. A disc
// robot of radius r can stand on the free cells farther than r from every occupied or unknown one;
// the floor it can reach is each connected piece of those. Adding obstacles shrinks the pieces by
// the obstacles' footprint grown by r, which is the price of storing anything; what must not happen
// is that a piece splits, leaving floor on the far side that the robot can no longer get to.

#include <cstddef>
#include <cstdint>
#include <vector>

#include "semmap/core/occupancy_grid.hpp"

namespace semmap::storage {

struct ReachabilityChange {
  double reachable_before_m2 = 0.0;  // cells a robot centre can stand on, without the new obstacles
  double reachable_after_m2 = 0.0;   // ... with them
  // Floor cut off: in every piece the obstacles split, all but its largest remaining part (parts
  // smaller than min_part_m2 are not counted: a pocket in a corner, not a place anyone goes).
  double cut_off_m2 = 0.0;
  std::size_t pieces_split = 0;
  bool blocks() const { return pieces_split > 0; }
};

// The map's reachable pieces, computed once, against which added obstacles are checked. map:
// cells >= 65 and unknown (< 0) are obstacles, as is everything outside the grid. Throws
// std::invalid_argument when robot_radius_m or min_part_m2 is negative or not finite.
class ReachabilityCheck {
 public:
  ReachabilityCheck(const OccupancyGrid& map, double robot_radius_m, double min_part_m2);
  // added_obstacles: per cell of the map (row-major), 1 where something new stands. Throws
  // std::invalid_argument when its size is not the map's.
  ReachabilityChange change(const std::vector<std::uint8_t>& added_obstacles) const;

 private:
  OccupancyGrid map_;  // a copy: the check may outlive the caller's grid
  double robot_radius_m_, min_part_m2_;
  std::vector<int> piece_;  // per cell: 0 where a robot centre cannot stand, else its piece (1-based)
  std::size_t standable_cells_ = 0;
};

}  // namespace semmap::storage
