#pragma once
// The storage suggestion as people look at it (seed Figure 6b): the decluttered map (free white,
// occupied black, unknown grey), storage regions in yellow, busy cells light red and the busy flow
// locations as red crosses, north (map +y) up.

#include <string>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/storage/storage_finder.hpp"

namespace semmap::storage {

// One pixel per cell, scaled up by an integer factor for small maps (at most max_pixels per
// side). Throws std::runtime_error when the file cannot be written.
void write_storage_png(const std::string& path, const OccupancyGrid& decluttered, const StorageResult& result,
                       int max_pixels = 3000);

}  // namespace semmap::storage
