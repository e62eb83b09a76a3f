#pragma once

#include "semmap/runtime/registry.hpp"
#include "semmap/runtime/topics.hpp"

namespace semmap::places {

// semmap/places (semmap::msg::PlaceCategories), map-like. Here rather than in runtime/topics.hpp
// until the recorder knows the type (MessageKind, known_topics): not done yet.
inline const runtime::TopicSpec kPlacesTopic{"semmap/places", "map"};

// Registers the `places` component type.
void register_places_component(runtime::ComponentRegistry& registry);

}  // namespace semmap::places
