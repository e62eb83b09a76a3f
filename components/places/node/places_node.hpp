#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::places {

// Registers the `places` component type.
void register_places_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::places
