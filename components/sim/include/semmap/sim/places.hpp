#pragma once
// Ground-truth place labels of a robot position: which region (hall) it is in, and whether it is
// in an aisle beside a rack, at the border (just past a rack's end), or out of the aisles.

#include <string>

#include "semmap/sim/ground_truth.hpp"

namespace semmap::sim {

struct PlaceLabel {
  std::string region;  // the first world region containing the position, or "" when none
  std::string aisle;   // in_aisle, border or out_of_aisle
};

// in_aisle: beside an open face of a rack, within `aisle_reach_m` of it, between its ends;
// border: within `border_m` past either end of a rack, laterally within its aisles;
// out_of_aisle: anywhere else.
PlaceLabel place_label(const BuiltWorld& world, const Eigen::Vector2d& position_m, double aisle_reach_m = 2.5,
                       double border_m = 3.0);

}  // namespace semmap::sim
