#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::sim {

// Registers the `sim` component type.
void register_sim_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::sim
