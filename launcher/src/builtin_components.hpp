#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::launcher {

// Every component type semmap ships, by the name configs use.
runtime::ComponentRegistry builtin_components();

}  // namespace semmap::launcher
