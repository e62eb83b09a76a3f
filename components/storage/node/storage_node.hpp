#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::storage {

// Registers the `storage` component type.
void register_storage_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::storage
