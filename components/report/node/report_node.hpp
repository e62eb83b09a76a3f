#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::report {

// Registers the `report` component type.
void register_report_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::report
