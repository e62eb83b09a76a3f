#pragma once
// CliffMap <-> msg::FlowMap (idl/FlowMap.idl), for the flow node and for components that read
// semmap/flow (storage). Lossless: a round trip gives the same map (observations per location
// aside, which the message does not carry).

#include <semmap/msg/FlowMap.h>

#include <cstdint>
#include <string>

#include "semmap/flow/cliff_map.hpp"

namespace semmap::flow {

void to_msg(const CliffMap& map, const std::string& robot_id, std::int64_t stamp_ns, std::uint32_t version,
            std::uint64_t observations, msg::FlowMap& out);

CliffMap from_msg(const msg::FlowMap& message);

}  // namespace semmap::flow
