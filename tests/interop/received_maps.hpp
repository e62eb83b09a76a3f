#pragma once
// What the Cyclone DDS client makes of the map samples it receives: the idlc-generated C structs
// (built from semmap's idl/ by Cyclone's idlc, not fastddsgen) turned into semmap's own types and
// file formats, so that a test compares them with what semmap's components wrote themselves, and a
// JSON summary per sample (sizes, version, CRC-32 of the bulk data) for everything else.

#include <nlohmann/json.hpp>

#include <string>
#include <vector>

#include "DeclutteredGrid.h"
#include "FlowMap.h"
#include "OccupancyGrid.h"
#include "PickSlots.h"
#include "PlaceCategories.h"
#include "StorageRegions.h"
#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/pick_slots.hpp"

#ifdef SEMMAP_CLIENT_IDL_RENAMED
// The client built against tests/interop/idl_renamed, where the grid's type is OccupancyGridV2:
// the same code, under the other name.
typedef semmap_msg_OccupancyGridV2 semmap_msg_OccupancyGrid;
#define semmap_msg_OccupancyGrid_desc semmap_msg_OccupancyGridV2_desc
#endif

namespace semmap::interop {

// Throw std::invalid_argument naming the robot and field when a sample is inconsistent (a cell
// count that is not width * height, a cell value that is neither 0..100 nor 255 for unknown).
OccupancyGrid to_grid(const semmap_msg_OccupancyGrid& msg);
OccupancyGrid to_grid(const semmap_msg_DeclutteredGrid& msg);
std::vector<PickSlot> to_pick_slots(const semmap_msg_PickSlots& msg);

// {"robot_id", "version", "stamp_ns", "frame_id", ...type-specific sizes and checksums}.
nlohmann::json summary(const semmap_msg_OccupancyGrid& msg);
nlohmann::json summary(const semmap_msg_DeclutteredGrid& msg);
nlohmann::json summary(const semmap_msg_PickSlots& msg);
nlohmann::json summary(const semmap_msg_StorageRegions& msg);
nlohmann::json summary(const semmap_msg_FlowMap& msg);
nlohmann::json summary(const semmap_msg_PlaceCategories& msg);

// The robot (instance key) of a sample: the first member of every semmap topic type.
inline std::string robot_of(const char* robot_id) { return robot_id == nullptr ? std::string() : robot_id; }

}  // namespace semmap::interop
