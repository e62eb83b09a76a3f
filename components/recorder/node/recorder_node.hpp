#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::recorder {

// Registers the `recorder` component type.
void register_recorder_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::recorder
