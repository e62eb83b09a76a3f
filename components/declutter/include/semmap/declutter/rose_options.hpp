#pragma once
// Options of ROSE decluttering (docs/methods/declutter.md). Defaults: the original's Orkla
// configuration (tkucner/rose, confs/orkla_2021_03_04.json) where it has one, else its code.

#include <optional>

#include "semmap/core/options.hpp"

namespace semmap::declutter {

struct RoseOptions {
  // A cell is occupied (1 in the binary map) when its value is >= this percent; free and unknown
  // cells are 0. 65 is map_saver's occupied bound (cells written as black).
  int occupied_min_percent = 65;
  // Orientation bins of the unfolded spectrum over the full circle [0, 2 pi). 720: 0.5 deg bins;
  // peaks are refined below a bin by a parabola through the peak bin and its neighbours.
  int orientation_bins = 720;
  // A peak of the cumulative amplitude per orientation counts when its prominence is at least
  // peak_height * (max - min) of that profile (the original's peak_height; Orkla: 0.05).
  double peak_height = 0.05;
  // Gaussian smoothing of the profile over orientation, sigma in bins (Orkla: on, 0.5).
  bool smooth = true;
  double smoothing_sigma_bins = 0.5;
  // Two peaks form a direction when they lie pi apart within this tolerance (original: 0.1 rad).
  double pair_angle_tolerance_rad = 0.1;
  // Half-width of the band kept around each peak direction in the spectrum, in frequency cells
  // (original: its line offset par = 50 over a normal of length 20, i.e. 2.5 cells).
  double band_half_width_cells = 2.5;
  // Threshold on the score (normalised to [0, 1] by its maximum over occupied cells): the fixed
  // filter_level (the original's Orkla value 0.18, which its ROSE.py applies), or automatic (the
  // two-component Gaussian mixture of its histogram_filtering). Fixed by default: where clutter is
  // scarce the mixture splits the walls themselves by length (furnished floor plans: 0.71 of the
  // walls kept, against 0.95 at 0.18; docs/methods/declutter.md).
  bool automatic_threshold = false;
  double filter_level = 0.18;

  std::optional<OptionError> Validate() const;
};

}  // namespace semmap::declutter
