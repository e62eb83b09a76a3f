#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::occupancy {

// Registers the `occupancy` component type.
void register_occupancy_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::occupancy
