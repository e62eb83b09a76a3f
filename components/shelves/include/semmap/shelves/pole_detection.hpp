#pragma once
// Seed §3.1 up to the pole clusters: the floor estimated (occupancy's RANSAC plane + tiles), the
// points outside the band h_min_m .. h_max_m above it removed, each point's local shape
// (shape_classification.hpp), pole points clustered at the radius r, clusters of fewer than m
// points dropped. One pole often comes out as several clusters stacked up (beams and goods cut
// its points): clusters within merge_m of each other in x-y are one pole, and its vertical
// extent is what it spans together.

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/occupancy/ground_plane.hpp"
#include "semmap/shelves/shape_classification.hpp"

namespace semmap::shelves {

struct PoleOptions {
  ShapeOptions shape;            // r (radius_m) and t_l (line_threshold)
  double h_min_m = 0.2;          // above the floor: poles are searched from here ...
  double h_max_m = 4.0;          // ... to here (rack tops, lights and the ceiling above)
  int min_pole_points = 5;       // m: smaller pole clusters are stray evidence
  double merge_m = 0.1;          // stacked clusters this near in x-y are one pole (a pole width: the edges of two
                                 // pallets side by side, 0.15-0.2 m apart, must stay two)
  double band_cell_m = 0.1;      // the overlay's top view of the band
  double floor_tolerance_m = 0.1;  // points this near the floor are floor seen (free floor where nothing stands in the band)

  std::optional<OptionError> Validate() const;
};

struct Pole {
  Eigen::Vector2d xy_m = Eigen::Vector2d::Zero();
  std::size_t points = 0;
  double bottom_m = 0.0, top_m = 0.0;  // height above the floor
};

struct PoleDetection {
  std::optional<occupancy::Floor> floor;  // empty: no floor found, nothing else either
  std::vector<Eigen::Vector3f> band;      // the points in the band
  std::vector<Pole> poles;
  std::size_t pole_points = 0;
  std::vector<Eigen::Vector2f> band_cells_m;
  std::vector<Eigen::Vector2f> floor_cells_m;  // band_cell_m cells with floor points
};

// points: finite, map frame. Throws std::invalid_argument naming the field for bad options.
PoleDetection detect_poles(const std::vector<Eigen::Vector3f>& points, const PoleOptions& options);

}  // namespace semmap::shelves
