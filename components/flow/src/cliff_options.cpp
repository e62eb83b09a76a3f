#include "semmap/flow/cliff_options.hpp"

namespace semmap::flow {

std::optional<OptionError> CliffOptions::Validate() const {
  if (auto e = require_positive("grid_m", grid_m)) return e;
  if (auto e = require_positive("radius_m", radius_m)) return e;
  if (auto e = require_in_range("grid_origin_x_m", grid_origin_x_m, -1e7, 1e7)) return e;
  if (auto e = require_in_range("grid_origin_y_m", grid_origin_y_m, -1e7, 1e7)) return e;
  // Fewer than 2 leave nothing to spread a mixture over.
  if (auto e = require_in_range("min_observations", min_observations, 2, 1000000)) return e;
  if (auto e = require_non_negative("still_speed_mps", still_speed_mps)) return e;
  if (auto e = require_non_negative("bandwidth_heading_rad", bandwidth_heading_rad)) return e;
  if (auto e = require_non_negative("bandwidth_speed_mps", bandwidth_speed_mps)) return e;
  if (auto e = require_positive("min_std_heading_rad", min_std_heading_rad)) return e;
  if (auto e = require_positive("min_std_speed_mps", min_std_speed_mps)) return e;
  if ((bandwidth_heading_rad > 0.0) != (bandwidth_speed_mps > 0.0)) {
    return OptionError{"bandwidth_speed_mps", "must be 0 exactly when bandwidth_heading_rad is 0 (both automatic or both given)"};
  }
  if (auto e = require_in_range("mean_shift_stop_fraction", mean_shift_stop_fraction, 1e-9, 0.5)) return e;
  if (auto e = require_positive("mean_shift_max_iterations", mean_shift_max_iterations)) return e;
  if (auto e = require_positive("em_epsilon", em_epsilon)) return e;
  if (auto e = require_positive("em_max_iterations", em_max_iterations)) return e;
  if (auto e = require_in_range("winding_number", winding_number, 0, 5)) return e;
  if (auto e = require_in_range("max_fit_observations", max_fit_observations, 2, 2000)) return e;
  return std::nullopt;
}

}  // namespace semmap::flow
