#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::flow {

// Registers the `flow` component type.
void register_flow_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::flow
