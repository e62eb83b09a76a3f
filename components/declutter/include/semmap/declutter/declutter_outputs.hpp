#pragma once
// The files `semmap declutter` and the declutter node write (docs/formats.md, "Declutter outputs"):
//   decluttered.yaml + decluttered.pgm  the decluttered map (map_server, the input's geometry)
//   score.png    the score to look at: occupied cells coloured by score (viridis, dark = low =
//                clutter), free white, unknown grey
//   score.pgm    the score to read back: 8-bit, 0 where not occupied, else 1 + round(254 * score)
//                (score = (v - 1) / 254); top image row = highest grid row, like the map's PGM
//   removed.png  the input map (free white, unknown grey, occupied black), removed cells yellow
//   rose.json    threshold, automatic flag, directions, counts, timings, the mixture, the options

#include <string>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/declutter/declutter.hpp"

namespace semmap::declutter {

// rose.json's content (a JSON object, indented).
std::string rose_summary_json(const DeclutterResult& result, const RoseOptions& options);

// Writes the files above into `dir` (created when missing). Throws std::runtime_error naming the
// file when one cannot be written.
void write_declutter_outputs(const std::string& dir, const OccupancyGrid& input, const DeclutterResult& result,
                             const RoseOptions& options);

}  // namespace semmap::declutter
