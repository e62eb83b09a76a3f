#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::declutter {

// Registers the `declutter` component type.
void register_declutter_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::declutter
