#include "semmap/declutter/rose_options.hpp"

#include <cmath>

namespace semmap::declutter {

std::optional<OptionError> RoseOptions::Validate() const {
  if (auto e = require_in_range("occupied_min_percent", occupied_min_percent, 1, 100)) return e;
  if (orientation_bins < 8 || orientation_bins % 2 != 0) {
    return OptionError{"orientation_bins", "must be even and >= 8 (got " + std::to_string(orientation_bins) + ")"};
  }
  if (!std::isfinite(peak_height)) return OptionError{"peak_height", "must be finite"};
  if (auto e = require_in_range("peak_height", peak_height, 0.0, 1.0)) return e;
  if (!std::isfinite(smoothing_sigma_bins)) return OptionError{"smoothing_sigma_bins", "must be finite"};
  if (auto e = require_positive("smoothing_sigma_bins", smoothing_sigma_bins)) return e;
  if (!std::isfinite(pair_angle_tolerance_rad)) return OptionError{"pair_angle_tolerance_rad", "must be finite"};
  if (auto e = require_in_range("pair_angle_tolerance_rad", pair_angle_tolerance_rad, 0.0, M_PI / 2)) return e;
  if (!std::isfinite(band_half_width_cells)) return OptionError{"band_half_width_cells", "must be finite"};
  if (auto e = require_positive("band_half_width_cells", band_half_width_cells)) return e;
  if (!std::isfinite(filter_level)) return OptionError{"filter_level", "must be finite"};
  if (auto e = require_in_range("filter_level", filter_level, 0.0, 1.0)) return e;
  return std::nullopt;
}

}  // namespace semmap::declutter
