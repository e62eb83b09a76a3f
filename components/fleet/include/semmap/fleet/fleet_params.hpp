#pragma once
// The fleet_map component's params (docs/configuration.md, "fleet_map") into FleetMapOptions.

#include "semmap/core/config.hpp"
#include "semmap/fleet/fleet_options.hpp"

namespace semmap::fleet {

// Reads robots (a list, or `all`), default_T_fleet_robotmap, default_people_frame, id_stride and
// map_voxel_m; throws config::ConfigError naming file, line and key for a bad value, a robot
// listed twice or the fleet's own id. Other keys are left for the node.
FleetMapOptions read_fleet_map_options(const config::Node& params);

}  // namespace semmap::fleet
