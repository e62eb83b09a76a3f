#pragma once
// StorageResult <-> msg::StorageRegions (semmap/storage). The message carries the suggestion as a
// reader needs it: regions, busy locations, areas and the storage mask in the map's geometry.

#include <semmap/msg/StorageRegions.h>

#include "semmap/storage/storage_finder.hpp"

namespace semmap::storage {

// Fills everything but robot_id, header and version.
void to_msg(const StorageResult& result, msg::StorageRegions& out);

// The result as the storage component had it: grid geometry (cells left empty: the message holds
// no map), storage mask, regions, busy locations and areas. Not in the message: the busy cells
// (all 0) and the notes (empty). Throws std::invalid_argument when the mask does not fill width * height.
StorageResult from_msg(const msg::StorageRegions& in);

}  // namespace semmap::storage
