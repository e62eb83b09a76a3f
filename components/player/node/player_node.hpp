#pragma once

#include "semmap/runtime/registry.hpp"

namespace semmap::player {

// Registers the `player` component type.
void register_player_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::player
