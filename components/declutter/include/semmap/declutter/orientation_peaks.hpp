#pragma once
// Peaks of a circular profile (the cumulative spectrum amplitude per orientation) by prominence,
// as scipy.signal.find_peaks does on a periodic signal, and their pairing pi apart.

#include <vector>

namespace semmap::declutter {

struct OrientationPeak {
  int bin = 0;
  double angle_rad = 0;   // refined (parabola through the bin and its neighbours), in [0, 2 pi)
  double prominence = 0;
};

// Local maxima (a plateau counts once, at its middle) of the circular `profile` whose prominence
// is at least min_prominence; the profile covers [0, 2 pi) in equal bins.
std::vector<OrientationPeak> find_circular_peaks(const std::vector<double>& profile, double min_prominence);

// Circular Gaussian smoothing, sigma in bins (kernel truncated at 4 sigma, as scipy's).
std::vector<double> smooth_circular(const std::vector<double>& profile, double sigma_bins);

// One angle in [0, pi) per pair of peaks that lie pi apart within tolerance_rad (the circular
// mean of the two, folded to [0, pi)); each peak is used once, strongest pairs first.
std::vector<double> pair_opposite_peaks(const std::vector<OrientationPeak>& peaks, double tolerance_rad);

}  // namespace semmap::declutter
