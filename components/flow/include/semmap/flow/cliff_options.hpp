#pragma once
// Parameters of a CLiFF-map build (docs/methods/flow.md): where the locations are, which
// observations each one sees, and how its semi-wrapped Gaussian mixture is fitted.

#include <optional>

#include "semmap/core/options.hpp"

namespace semmap::flow {

struct CliffOptions {
  // Locations: a square lattice origin + k * grid_m over the observations' bounding box. THÖR's
  // reference map (thor1/reference_cliff.csv) uses 0.5 m; the reference implementation's
  // pedestrian example 1 m for sparser data.
  double grid_m = 0.5;
  double grid_origin_x_m = 0.0;  // a lattice node (to line the lattice up with another map)
  double grid_origin_y_m = 0.0;
  // A location sees the observations within this distance (the reference's rangesearch radius).
  // 0.5 m with the 0.5 m grid: neighbouring locations share observations, as in the reference.
  double radius_m = 0.5;
  // Fewer observations within radius_m: no location there (the reference needs more than 2).
  int min_observations = 3;
  // Slower than this counts as standing still: it counts for q (the motion ratio) but not for the
  // direction mixture. The reference drops exactly speed == 0; a tracker's noisy speed is never 0.
  double still_speed_mps = 0.05;
  // Mean-shift kernel (heading, speed): 0 = per location from the data by the reference's rule
  // (Silverman's rule of thumb, (4 v^5 / 3n)^(1/5) of each variance v); otherwise this standard
  // deviation.
  double bandwidth_heading_rad = 0.0;
  double bandwidth_speed_mps = 0.0;
  // Spread floor (standard deviations) of the data, the kernel and every fitted component: a flow
  // where everybody walks the same line at the same speed (a simulation, a conveyor of people)
  // has no spread, and without a floor it would get no component at all. Real tracks spread far
  // more (THÖR1: tens of degrees), so the floor does not bind there.
  double min_std_heading_rad = 0.02;  // ~1.1 deg
  double min_std_speed_mps = 0.02;
  double mean_shift_stop_fraction = 1e-3;  // a shift below this share of the kernel has converged
  int mean_shift_max_iterations = 1000;    // per point (the reference has no cap)
  // EM on the semi-wrapped mixture (the reference's values).
  double em_epsilon = 1e-5;     // stop when the log-likelihood changes less than this
  int em_max_iterations = 500;
  int winding_number = 1;       // heading wrapped over 2 pi k, k in [-winding_number, winding_number]
  // At EM's convergence, merge two components whose mixture has a single mode along its ridgeline
  // and go on: one flow fitted by several overlapping components becomes one. The reference
  // implementation has this (its "ridgeline analysis", a different unimodality test) switched off.
  bool merge_unimodal_pairs = true;
  // More moving observations at one location than this: a regular subsample of them is fitted
  // (mean-shift and the clustering are quadratic in the count, EM's merges worse); p and q still
  // count all of them. 250 samples pin a flow's mean heading to a few degrees; 5000 spread
  // samples at one spot took 34 s a location with 2000 (issue 18), 0.1 s with 250.
  int max_fit_observations = 250;

  std::optional<OptionError> Validate() const;
};

}  // namespace semmap::flow
