#pragma once
// The files `semmap storage` and the storage component write (docs/formats.md, "Storage"):
//   storage.json          the regions, the areas, the busy threshold and the notes
//   storage.geojson       layer "storage": one Polygon per region, one Point per busy flow location
//   storage_mask.yaml/pgm a map_server map of the decluttered map's geometry: storage cells
//                         occupied (black), every other cell free (white)
//   storage.png           see storage_render.hpp

#include <string>

#include "semmap/storage/storage_finder.hpp"

namespace semmap::storage {

std::string storage_json(const StorageResult& result, const StorageOptions& options);

// Writes storage.json, storage.geojson and storage_mask.yaml + .pgm into directory (created when
// missing). Throws std::runtime_error naming a file it cannot write.
void write_storage(const std::string& directory, const StorageResult& result, const StorageOptions& options);

}  // namespace semmap::storage
