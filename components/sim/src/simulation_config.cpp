#include "semmap/sim/simulation_config.hpp"

namespace semmap::sim {

void read_simulation_options(const config::Node& n, SimulationOptions& o) {
  o.speed_mps = n.optional("speed_mps", o.speed_mps);
  o.turn_rate_radps = n.optional("turn_rate_radps", o.turn_rate_radps);
  o.duration_s = n.optional("duration_s", o.duration_s);
  o.seed = n.optional("seed", o.seed);
  o.people = n.optional("people", o.people);
  if (auto l = n.optional_child("lidar")) {
    LidarOptions& x = o.lidar;
    x.rings = l->optional("rings", x.rings);
    x.vertical_fov_deg = l->optional("vertical_fov_deg", x.vertical_fov_deg);
    x.azimuth_step_deg = l->optional("azimuth_step_deg", x.azimuth_step_deg);
    x.rate_hz = l->optional("rate_hz", x.rate_hz);
    x.min_range_m = l->optional("min_range_m", x.min_range_m);
    x.max_range_m = l->optional("max_range_m", x.max_range_m);
    x.range_noise_m = l->optional("range_noise_m", x.range_noise_m);
    x.dropout_probability = l->optional("dropout_probability", x.dropout_probability);
    x.mount_height_m = l->optional("mount_height_m", x.mount_height_m);
    l->check(x.Validate());
  }
  if (auto d = n.optional_child("odometry")) {
    OdometryOptions& x = o.odometry;
    x.translation_noise = d->optional("translation_noise", x.translation_noise);
    x.yaw_noise_rad_per_m = d->optional("yaw_noise_rad_per_m", x.yaw_noise_rad_per_m);
    x.yaw_bias_rad_per_m = d->optional("yaw_bias_rad_per_m", x.yaw_bias_rad_per_m);
    d->check(x.Validate());
  }
  if (auto d = n.optional_child("detector")) {
    DetectorOptions& x = o.detector;
    x.range_m = d->optional("range_m", x.range_m);
    x.miss_probability = d->optional("miss_probability", x.miss_probability);
    x.position_noise_m = d->optional("position_noise_m", x.position_noise_m);
    x.false_positives_per_scan = d->optional("false_positives_per_scan", x.false_positives_per_scan);
    d->check(x.Validate());
  }
  n.check(o.Validate());
}

}  // namespace semmap::sim
