#pragma once
// ROSE decluttering (Kucner et al.): the dominant directions of an occupancy grid from its 2D DFT,
// a per-cell score of how well each occupied cell fits them, and the grid with the cells that
// score below a threshold made free. Method and parameters: docs/methods/declutter.md.
//
// Direction convention: directions_rad are the directions of the STRUCTURE (walls, rack rows) in
// the map frame, in [0, pi): a map of walls along the map's x axis gives 0. (The spectrum of such
// a map has its energy along ky, i.e. perpendicular to the walls; the conversion is done inside.)

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/resource_limits.hpp"
#include "semmap/declutter/gaussian_mixture.hpp"
#include "semmap/declutter/rose_options.hpp"

namespace semmap::declutter {

enum class DeclutterStatus {
  kOk,
  kNoOccupiedCells,       // nothing to score: the grid comes back unchanged
  kNoDominantDirections,  // no peak pair: nothing can be judged, nothing is removed
};

struct DeclutterTimings {
  double binarise_ms = 0;  // binary map + padding
  double dft_ms = 0;       // forward DFT
  double unfold_ms = 0;    // magnitude, shift, polar unfolding, profile
  double peaks_ms = 0;     // smoothing, peaks, pairs
  double inverse_ms = 0;   // band mask, inverse DFT, scores
  double gmm_ms = 0;       // automatic threshold (0 when fixed)
  double total_ms = 0;
};

struct DeclutterResult {
  DeclutterStatus status = DeclutterStatus::kOk;
  OccupancyGrid decluttered;   // the input's geometry; removed cells are OccupancyGrid::kFree
  // Per cell (row-major like the grid): |mu_N| / max over occupied cells, in [0, 1]; NaN where the
  // cell is not occupied (and everywhere when status != kOk).
  std::vector<float> score;
  std::vector<std::uint8_t> removed;  // per cell: 1 where an occupied cell was made free
  double threshold = 0;               // cells with score < threshold were removed (NaN when not kOk)
  bool threshold_automatic = false;
  std::optional<GaussianMixture2> mixture;  // the fitted mixture when automatic and fitted
  bool threshold_between_means = false;     // see MixtureThreshold
  std::vector<double> directions_rad;       // structure directions, map frame, [0, pi), strongest first
  std::vector<double> orientation_profile;  // cumulative amplitude per spectrum orientation bin (after smoothing)
  int dft_size = 0;                         // side of the square DFT
  std::size_t occupied_cells = 0;
  std::size_t removed_cells = 0;
  DeclutterTimings timings;
};

// Throws std::invalid_argument when the options or the grid do not validate (naming the field), or
// when the grid, or the square its DFT works on (side: the grid's longer side), has more than
// limits.max_grid_cells cells: a 40000 x 1 grid would need a 40000 x 40000 transform.
DeclutterResult declutter(const OccupancyGrid& grid, const RoseOptions& options = {},
                          const ResourceLimits& limits = default_resource_limits());

const char* to_string(DeclutterStatus status);

}  // namespace semmap::declutter
