#pragma once
// The robot id of the fleet map: a pseudo-robot whose instance of every topic is the merged map of
// the robots the fleet_map component reads (docs/fleet.md). A real robot must not use it.

namespace semmap {

inline constexpr char kFleetRobotId[] = "fleet";

}  // namespace semmap
