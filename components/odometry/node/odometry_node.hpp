#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::odometry {

// Registers the `odometry` component type.
void register_odometry_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::odometry
