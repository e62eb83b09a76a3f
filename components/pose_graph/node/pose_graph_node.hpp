#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::pose_graph {

// Registers the `pose_graph` component type.
void register_pose_graph_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::pose_graph
