#pragma once
// The odometry's options as config keys (docs/configuration.md, "odometry"), strictly read: the
// odometry component's params and the `odometry:` section of `semmap map --params`.

#include "semmap/core/config.hpp"
#include "semmap/odometry/lidar_odometry.hpp"
#include "semmap/odometry/multi_hypothesis_odometry.hpp"

namespace semmap::odometry {

inline void read_odometry_options(const config::Node& params, LidarOdometryOptions& o) {
  o.registration.planar = params.optional("planar", o.registration.planar);
  // resolutions_m: the levels of the path that runs (3D unless planar).
  std::vector<double>& levels = o.registration.planar ? o.registration.resolutions_m : o.resolutions_3d_m;
  levels = params.optional_list("resolutions_m", levels);
  o.min_range_m = params.optional("min_range_m", o.min_range_m);
  o.max_range_m = params.optional("max_range_m", o.max_range_m);
  o.voxel_m = params.optional("voxel_m", o.voxel_m);
  o.coarse_level_without_wheel_m = params.optional("coarse_level_without_wheel_m", o.coarse_level_without_wheel_m);
  o.floor_cells_height_only = params.optional("floor_cells_height_only", o.floor_cells_height_only);
  o.keyframe_translation_m = params.optional("keyframe_translation_m", o.keyframe_translation_m);
  o.keyframe_rotation_rad = params.optional("keyframe_rotation_deg", o.keyframe_rotation_rad * 180.0 / M_PI) * M_PI / 180.0;
  o.local_map_keyframes = params.optional("local_map_keyframes", o.local_map_keyframes);
  o.use_prior = params.optional("use_prior", o.use_prior);
  o.prior_sigma_translation_m = params.optional("prior_sigma_translation_m", o.prior_sigma_translation_m);
  o.prior_sigma_rotation_rad = params.optional("prior_sigma_rotation_deg", o.prior_sigma_rotation_rad * 180.0 / M_PI) * M_PI / 180.0;
  o.correlative_2d = params.optional("correlative_2d", o.correlative_2d);
  o.d2d_max_score_loss = params.optional("d2d_max_score_loss", o.d2d_max_score_loss);
  o.still_seed_turn_rad = params.optional("still_seed_turn_deg", o.still_seed_turn_rad * 180.0 / M_PI) * M_PI / 180.0;
  o.correlative.window_xy_m = params.optional("correlative_window_m", o.correlative.window_xy_m);
  o.correlative.sigma_m = params.optional("correlative_sigma_m", o.correlative.sigma_m);
  o.correlative.window_yaw_rad = params.optional("correlative_window_deg", o.correlative.window_yaw_rad * 180.0 / M_PI) * M_PI / 180.0;
  o.correlative.guess_penalty = params.optional("correlative_penalty", o.correlative.guess_penalty);
  o.correlative.free_space_penalty = params.optional("correlative_free_space_penalty", o.correlative.free_space_penalty);
  o.correlative.penalty_distance_m = params.optional("correlative_penalty_distance_m", o.correlative.penalty_distance_m);
  o.correlative.penalty_yaw_rad = params.optional("correlative_penalty_deg", o.correlative.penalty_yaw_rad * 180.0 / M_PI) * M_PI / 180.0;
  auto error = o.Validate();
  if (error && error->field == "keyframe_rotation_rad") error->field = "keyframe_rotation_deg";
  if (error && error->field == "prior_sigma_rotation_rad") error->field = "prior_sigma_rotation_deg";
  if (error && error->field == "still_seed_turn_rad") error->field = "still_seed_turn_deg";
  if (error && error->field == "correlative.window_xy_m") error->field = "correlative_window_m";
  if (error && error->field == "correlative.window_yaw_rad") error->field = "correlative_window_deg";
  if (error && error->field == "correlative.sigma_m") error->field = "correlative_sigma_m";
  if (error && error->field == "correlative.guess_penalty") error->field = "correlative_penalty";
  if (error && error->field == "correlative.free_space_penalty") error->field = "correlative_free_space_penalty";
  if (error && error->field == "correlative.penalty_distance_m") error->field = "correlative_penalty_distance_m";
  if (error && error->field == "correlative.penalty_yaw_rad") error->field = "correlative_penalty_deg";
  if (error && (error->field == "resolutions_3d_m" || error->field == "registration.resolutions_m")) error->field = "resolutions_m";
  params.check(error);
}

// The offline mapper's hypotheses (`semmap map --params`, `odometry:` section; the odometry
// component runs one hypothesis).
inline void read_hypothesis_options(const config::Node& params, MultiHypothesisOptions& o) {
  o.max_hypotheses = params.optional("max_hypotheses", o.max_hypotheses);
  o.branch_margin = params.optional("hypothesis_branch_margin", o.branch_margin);
  o.prune_margin = params.optional("hypothesis_prune_margin", o.prune_margin);
  o.decision_lag_scans = params.optional("hypothesis_decision_lag_scans", o.decision_lag_scans);
  auto error = o.Validate();
  if (error && error->field != "max_hypotheses") error->field = "hypothesis_" + error->field;
  params.check(error);
}

}  // namespace semmap::odometry
