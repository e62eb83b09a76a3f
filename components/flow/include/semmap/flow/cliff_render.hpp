#pragma once
// A picture of a CLiFF-map: each location's cell shaded by its intensity p, an arrow per mixture
// component (direction = mean heading, colour by heading, length ~ mean speed, width and opacity
// ~ weight x p), a legend beside it; optionally over an occupancy grid.

#include <optional>
#include <string>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/flow/cliff_map.hpp"

namespace semmap::flow {

struct CliffRenderOptions {
  double pixels_per_m = 60.0;
  double arrow_m_per_mps = 0.0;  // arrow length per m/s; 0: 0.9 grid steps per m/s
  std::string title;             // drawn in the legend
  std::optional<OccupancyGrid> background;  // drawn under the cells, extent grown to hold it
};

// Throws std::runtime_error when the image cannot be written, std::invalid_argument for an empty
// map without a background.
void write_cliff_png(const std::string& path, const CliffMap& map, const CliffRenderOptions& options);

}  // namespace semmap::flow
