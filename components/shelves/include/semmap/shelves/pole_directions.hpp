#pragma once
// Directions of lines of poles: a line's direction lives in (-pi/2, pi/2], and the warehouse's
// dominant one is the direction rack poles line up in.

#include <vector>

#include "semmap/shelves/pole_detection.hpp"

namespace semmap::shelves {

// A line's direction folded into (-pi/2, pi/2].
double wrap_half_pi(double yaw_rad);

// The mode of the directions between poles 0.3 m to max_pair_m apart (1 degree bins, mod 180,
// smoothed over three bins), refined to the mean of the pairs within 1.5 degrees of it. Rack
// poles line up along their racks (and, in a grid of racks, across them) far more often than in
// any other direction.
double dominant_pole_direction(const std::vector<Pole>& poles, double max_pair_m);

}  // namespace semmap::shelves
