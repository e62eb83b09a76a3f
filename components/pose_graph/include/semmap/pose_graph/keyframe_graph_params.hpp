#pragma once
// The keyframe graph's options as config keys (docs/configuration.md, "pose_graph"), strictly read:
// the pose_graph component's params and the `pose_graph:` section of `semmap map --params`.

#include "semmap/core/config.hpp"
#include "semmap/pose_graph/keyframe_graph.hpp"

namespace semmap::pose_graph {

inline void read_keyframe_graph_options(const config::Node& params, KeyframeGraphOptions& o) {
  auto& lc = o.loop_closure;
  lc.enabled = params.optional("loop_closure", lc.enabled);
  lc.search_radius_m = params.optional("search_radius_m", lc.search_radius_m);
  lc.min_keyframe_separation = params.optional("min_keyframe_separation", lc.min_keyframe_separation);
  lc.max_candidates = params.optional("max_candidates", lc.max_candidates);
  lc.min_overlap = params.optional("min_overlap", lc.min_overlap);
  lc.overlap_voxel_m = params.optional("overlap_voxel_m", lc.overlap_voxel_m);
  lc.max_correction_m = params.optional("max_correction_m", lc.max_correction_m);
  lc.registration.resolutions_m = params.optional_list("loop_resolutions_m", lc.registration.resolutions_m);
  lc.global_resolutions_m = params.optional_list("global_resolutions_m", lc.global_resolutions_m);
  lc.verify_consistency = params.optional("verify_consistency", lc.verify_consistency);
  lc.consistency_window = params.optional("consistency_window", lc.consistency_window);
  lc.consistency_sigma = params.optional("consistency_sigma", lc.consistency_sigma);
  lc.consistency_min_gap = params.optional("consistency_min_gap", lc.consistency_min_gap);
  lc.dcs = params.optional("dcs", lc.dcs);
  lc.dcs_phi = params.optional("dcs_phi", lc.dcs_phi);
  lc.dcs_max_rounds = params.optional("dcs_max_rounds", lc.dcs_max_rounds);
  lc.dcs_disabled_scale = params.optional("dcs_disabled_scale", lc.dcs_disabled_scale);
  lc.global_search = params.optional("global_search", lc.global_search);
  lc.drift_fraction = params.optional("drift_fraction", lc.drift_fraction);
  lc.max_drift_reach_m = params.optional("max_drift_reach_m", lc.max_drift_reach_m);
  lc.global_max_candidates = params.optional("global_max_candidates", lc.global_max_candidates);
  lc.global_search_every = params.optional("global_search_every", lc.global_search_every);
  lc.submap_keyframes = params.optional("submap_keyframes", lc.submap_keyframes);
  lc.global_min_score = params.optional("global_min_score", lc.global_min_score);
  lc.global_min_margin = params.optional("global_min_margin", lc.global_min_margin);
  lc.ambiguity_exclusion_m = params.optional("ambiguity_exclusion_m", lc.ambiguity_exclusion_m);
  lc.ambiguity_exclusion_rad = params.optional("ambiguity_exclusion_rad", lc.ambiguity_exclusion_rad);
  lc.global_max_refinement_m = params.optional("global_max_refinement_m", lc.global_max_refinement_m);
  lc.global_max_refinement_rad = params.optional("global_max_refinement_rad", lc.global_max_refinement_rad);
  lc.global_full_weight_on_entry = params.optional("global_full_weight_on_entry", lc.global_full_weight_on_entry);
  lc.global_scan_voxel_m = params.optional("global_scan_voxel_m", lc.global_scan_voxel_m);
  lc.global_correlative.cell_m = params.optional("global_cell_m", lc.global_correlative.cell_m);
  lc.global_correlative.yaw_step_rad = params.optional("global_yaw_step_rad", lc.global_correlative.yaw_step_rad);
  o.planar = params.optional("planar", o.planar);
  o.optimizer.huber_delta = params.optional("huber_delta", o.optimizer.huber_delta);
  auto error = o.Validate();
  if (error && error->field == "loop_closure.registration.resolutions_m") error->field = "loop_resolutions_m";
  if (error && error->field == "loop_closure.global_correlative.cell_m") error->field = "global_cell_m";
  if (error && error->field == "loop_closure.global_correlative.yaw_step_rad") error->field = "global_yaw_step_rad";
  if (error && error->field.rfind("loop_closure.", 0) == 0) error->field = error->field.substr(13);
  if (error && error->field.rfind("optimizer.", 0) == 0) error->field = error->field.substr(10);
  params.check(error);
}

}  // namespace semmap::pose_graph
