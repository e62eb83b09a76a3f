#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::fleet {

// Registers the `fleet_map` component type.
void register_fleet_map_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::fleet
