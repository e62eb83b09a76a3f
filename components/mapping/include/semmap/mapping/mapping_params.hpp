#pragma once
// `semmap map --params FILE`: `odometry:` and `pose_graph:` take the keys of those components'
// params (docs/configuration.md), applied over the defaults for the input; `map_voxel_m` the map
// cloud's voxel. Strict: an unknown key is a ConfigError naming file, line and key.

#include <string>

#include "semmap/core/config.hpp"
#include "semmap/mapping/offline_mapper.hpp"
#include "semmap/odometry/odometry_params.hpp"
#include "semmap/pose_graph/keyframe_graph_params.hpp"

namespace semmap::mapping {

inline void read_mapping_params(const std::string& path, MappingOptions& options) {
  const config::Node root = config::Node::load_file(path);
  if (auto odometry = root.optional_child("odometry")) {
    odometry::read_hypothesis_options(*odometry, options.hypotheses);
    odometry::read_odometry_options(*odometry, options.odometry);
  }
  if (auto graph = root.optional_child("pose_graph")) pose_graph::read_keyframe_graph_options(*graph, options.graph);
  options.map_voxel_m = root.optional("map_voxel_m", options.map_voxel_m);
  root.check(require_non_negative("map_voxel_m", options.map_voxel_m));
  root.check_all_keys_used();
}

}  // namespace semmap::mapping
