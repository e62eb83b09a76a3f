#pragma once
// What `semmap places` writes (docs/formats.md, "Places"): places.json (per scan its file,
// category and path in the hierarchy; the tree), dendrogram.png and, with poses, positions.png.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/places/place_descriptor.hpp"
#include "semmap/places/place_hierarchy.hpp"

namespace semmap::places {

// places.json text. scan_files: one name per scan, in the categorisation's order.
std::string places_json(const PlaceCategories& categories, const std::vector<std::string>& scan_files,
                        const PlaceDescriptorOptions& options);

// A scan as the component knows it (from semmap/scans): its sequence number and stamp.
struct ScanStamp {
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
};

// The same, with "seq" and "stamp_ns" per scan instead of "file" (as the recorder writes semmap/places).
std::string places_json(const PlaceCategories& categories, const std::vector<ScanStamp>& scans,
                        const PlaceDescriptorOptions& options);

// The tree as an image: internal nodes at the height of their split distance, leaves at the bottom
// with "C<category> (<size>)". Throws std::runtime_error when the file cannot be written.
void write_dendrogram_png(const std::string& path, const PlaceCategories& categories, int width_px = 1200);

// Scan positions (x, y in the map frame, m) as dots coloured by category, over `map` when given
// (the image then covers the map; occupied dark, free white, unknown grey); scans without a position
// (nullopt) are left out. Throws std::runtime_error when the file cannot be written.
void write_positions_png(const std::string& path, const PlaceCategories& categories,
                         const std::vector<std::optional<Eigen::Vector2d>>& positions_m, int size_px = 1200,
                         const OccupancyGrid* map = nullptr);

// A distinct colour per category (BGR), the same in both images.
Eigen::Vector3i category_colour_bgr(int category);

}  // namespace semmap::places
