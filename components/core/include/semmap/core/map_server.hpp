#pragma once
// ROS map_server maps: a YAML file of metadata beside an image (PGM, PNG, ...), read with the
// semantics of map_server (those of ROS 2 nav2_map_server's map_io, whose trinary mode is ROS 1's),
// written like map_saver (trinary PGM).
//
// YAML keys (all but mode required, any other key is an error):
//   image            path of the image, relative to the YAML file's folder unless absolute
//   resolution       m per pixel, > 0
//   origin           [x_m, y_m, yaw_rad]: map-frame pose of the lower-left pixel's outer corner
//   negate           0 / 1 (or false / true)
//   occupied_thresh  in [0, 1], > free_thresh
//   free_thresh      in [0, 1]
//   mode             trinary (default), scale or raw
//
// Pixel -> cell, with v the pixel's mean over its colour channels (grey counts as R = G = B;
// in trinary mode an alpha channel is averaged in too, as map_server does) and maxval the
// image's full scale (255 for 8-bit images):
//   p = (maxval - v) / maxval, or p = v / maxval with negate (then black is free)
//   trinary: p > occupied_thresh -> 100, p < free_thresh -> 0, otherwise -1
//   scale:   a pixel that is not fully opaque -> -1; p > occupied_thresh -> 100,
//            p < free_thresh -> 0, otherwise rint((p - free) / (occupied - free) * 100)
//   raw:     round(v / maxval * 255) when in [0, 100], otherwise -1 (negate is ignored)
// Image row 0 (top) becomes grid row height - 1.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/resource_limits.hpp"

namespace semmap {

enum class MapMode { kTrinary, kScale, kRaw };

// The map YAML's contents.
struct MapMetadata {
  std::string image_path;   // resolved: as written when absolute, else joined to the YAML's folder
  std::size_t image_line = 0;  // line of the image key in the YAML, for error messages
  double resolution_m = 0.05;
  double origin_x_m = 0, origin_y_m = 0, origin_yaw_rad = 0;
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  MapMode mode = MapMode::kTrinary;
};

// A decoded image: samples interleaved per pixel, rows top first.
struct MapImage {
  int width = 0, height = 0;
  int channels = 1;    // 1 grey, 2 grey + alpha, 3 RGB, 4 RGBA
  int maxval = 255;    // full scale of a sample (255 for 8-bit, 65535 for 16-bit images)
  std::vector<std::uint16_t> samples;  // width * height * channels
};

// Throws ParseError (file, line, reason) for a missing or unknown key, a value of the wrong kind,
// resolution <= 0, a threshold outside [0, 1] or free_thresh >= occupied_thresh, an origin that
// is not 3 finite numbers, or an unknown mode. yaml_path names the errors and anchors the image.
MapMetadata parse_map_metadata(const std::string& yaml_text, const std::string& yaml_path);

// Reads the YAML and its image. Besides the metadata errors, throws ParseError naming the image
// path when the image is missing or cannot be decoded (and PGM errors, see parse_pgm), and a
// YAML or image that is not a regular file or is larger than limits.max_file_bytes.
OccupancyGrid read_map_server_yaml(const std::string& yaml_path, const ResourceLimits& limits = default_resource_limits());
OccupancyGrid parse_map_server_yaml(const std::string& yaml_text, const std::string& yaml_path,
                                    const ResourceLimits& limits = default_resource_limits());

// PGM (binary P5 and plain P2, maxval 1..255), read by semmap itself. Throws ParseError naming the
// file and the header line for a bad header, a value above maxval, or truncated pixel data.
// Bytes after the raster (Netpbm allows further images) are ignored. More than
// limits.max_grid_cells pixels is refused from the header, before anything is allocated.
MapImage read_pgm(const std::string& path, const ResourceLimits& limits = default_resource_limits());
MapImage parse_pgm(std::string_view bytes, const std::string& name_for_errors,
                   const ResourceLimits& limits = default_resource_limits());

// A PGM (by its magic "P2"/"P5" or a .pgm name) through parse_pgm, a PNG or BMP through OpenCV
// (8 or 16 bit) once its header's width x height is checked against limits.max_grid_cells; any
// other format is refused. Throws ParseError naming the path when unreadable.
MapImage read_map_image(const std::string& path, const ResourceLimits& limits = default_resource_limits());

// The cells the image means under the metadata's thresholds, negate and mode; the grid takes
// the metadata's resolution and origin. Throws std::invalid_argument when the image's sample
// count does not match its size.
OccupancyGrid to_occupancy_grid(const MapImage& image, const MapMetadata& metadata);

// Writes yaml_path and, beside it, a P5 PGM with the same stem (yaml "image:" names it
// relatively), like map_saver: cells -1 -> 205, 0..25 -> 254 (free), 65..100 -> 0 (occupied),
// 26..64 -> 205; negate 0, occupied_thresh 0.65, free_thresh 0.196, mode trinary. Numbers are
// written in their shortest exact form, so read_map_server_yaml gives back a grid with cells in
// {-1, 0, 100} exactly. Throws std::invalid_argument for an empty or inconsistent grid
// (OccupancyGrid::Validate) and std::runtime_error naming the file when it cannot be written.
void write_map_server(const std::string& yaml_path, const OccupancyGrid& grid);

}  // namespace semmap
