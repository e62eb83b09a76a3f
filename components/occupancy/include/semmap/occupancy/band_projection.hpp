#pragma once
// The 2D navigation map from the 3D voxel map: a column of voxels counts as occupied when one of
// its voxels in the height band h_min_m < h < h_max_m above the floor is occupied with enough
// probability; unknown when one holds more hits than misses without reaching that; free when
// neither and both ends of the band were seen clear: at the bottom, the
// floor itself was hit there or a band voxel within end_band_m of h_min_m was seen free; at the
// top, a band voxel within end_band_m of h_max_m was seen free. Unknown otherwise: space seen free
// only over a pallet whose sides alone were seen, or only under a pallet on a rack beam, is not
// free to drive. Voxels outside the band (the floor, the ceiling, lights) never mark it occupied.

#include <optional>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/options.hpp"
#include "semmap/occupancy/ground_plane.hpp"
#include "semmap/occupancy/voxel_occupancy.hpp"

namespace semmap::occupancy {

struct BandProjectionOptions {
  double h_min_m = 0.1;  // above the floor: below it the floor's own voxels and floor noise
  double h_max_m = 2.0;  // a forklift with its mast and load is about this tall
  // A band voxel at or above this marks the column occupied. 0.75 takes two hits more than misses
  // under the default sensor model: a person walking past is in a voxel for one keyframe, shelves
  // are hit from many.
  double occupied_probability = 0.75;
  double free_probability = 0.5;       // a voxel observed below this counts as seen free
  double end_band_m = 0.3;             // the bottom and top parts of the band that must be seen free

  std::optional<OptionError> Validate() const;
};

// The 2D grid has the voxel map's x-y geometry (same origin, resolution and cell boundaries).
// Without a ground plane (planar data: a 2D laser in one plane) every z layer counts.
OccupancyGrid project_band(const VoxelOccupancyMap& map, const std::optional<Floor>& ground,
                           const BandProjectionOptions& options);

}  // namespace semmap::occupancy
