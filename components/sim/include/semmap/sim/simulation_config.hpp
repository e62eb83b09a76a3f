#pragma once
// SimulationOptions from a config section (the sim component's params), strictly.

#include "semmap/core/config.hpp"
#include "semmap/sim/simulation.hpp"

namespace semmap::sim {

// Keys: speed_mps, turn_rate_radps, duration_s, seed, people, and the sections lidar (rings,
// vertical_fov_deg, azimuth_step_deg, rate_hz, min_range_m, max_range_m, range_noise_m,
// dropout_probability, mount_height_m), odometry (translation_noise, yaw_noise_rad_per_m,
// yaw_bias_rad_per_m) and detector (range_m, miss_probability, position_noise_m,
// false_positives_per_scan). Missing keys keep their defaults.
void read_simulation_options(const config::Node& node, SimulationOptions& options);

}  // namespace semmap::sim
