#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::shelves {

// Registers the `shelves` component type.
void register_shelves_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::shelves
