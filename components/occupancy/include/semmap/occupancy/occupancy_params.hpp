#pragma once
// The occupancy options as config keys (docs/configuration.md, "occupancy"), strictly read: the
// occupancy component's params and `semmap occupancy --params`. Angles in degrees.

#include <cmath>

#include "semmap/core/config.hpp"
#include "semmap/occupancy/occupancy_mapper.hpp"

namespace semmap::occupancy {

inline void read_occupancy_options(const config::Node& params, OccupancyOptions& o) {
  o.resolution_m = params.optional("resolution_m", o.resolution_m);
  o.band.h_min_m = params.optional("h_min_m", o.band.h_min_m);
  o.band.h_max_m = params.optional("h_max_m", o.band.h_max_m);
  o.band.occupied_probability = params.optional("occupied_probability", o.band.occupied_probability);
  o.band.free_probability = params.optional("free_probability", o.band.free_probability);
  o.band.end_band_m = params.optional("end_band_m", o.band.end_band_m);
  if (params.has("sensor_height_m")) o.sensor_height_m = params.required<double>("sensor_height_m");
  o.model.max_range_m = params.optional("max_range_m", o.model.max_range_m);
  o.model.p_hit = params.optional("p_hit", o.model.p_hit);
  o.model.p_miss = params.optional("p_miss", o.model.p_miss);
  o.model.p_clamp_min = params.optional("p_clamp_min", o.model.p_clamp_min);
  o.model.p_clamp_max = params.optional("p_clamp_max", o.model.p_clamp_max);
  o.ground.inlier_distance_m = params.optional("ground_inlier_distance_m", o.ground.inlier_distance_m);
  o.ground.max_tilt_rad = params.optional("ground_max_tilt_deg", o.ground.max_tilt_rad * 180.0 / M_PI) * M_PI / 180.0;
  o.max_height_m = params.optional("max_height_m", o.max_height_m);
  o.margin_m = params.optional("margin_m", o.margin_m);
  o.grow_margin_m = params.optional("grow_margin_m", o.grow_margin_m);
  o.max_memory_mb = params.optional("max_memory_mb", o.max_memory_mb);
  o.rebuild_translation_m = params.optional("rebuild_translation_m", o.rebuild_translation_m);
  o.rebuild_rotation_rad = params.optional("rebuild_rotation_deg", o.rebuild_rotation_rad * 180.0 / M_PI) * M_PI / 180.0;
  auto error = o.Validate();
  if (error && error->field == "max_tilt_rad") error->field = "ground_max_tilt_deg";
  if (error && error->field == "inlier_distance_m") error->field = "ground_inlier_distance_m";
  if (error && error->field == "rebuild_rotation_rad") error->field = "rebuild_rotation_deg";
  params.check(error);
}

}  // namespace semmap::occupancy
