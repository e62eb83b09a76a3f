#include "semmap/occupancy/band_projection.hpp"

#include <algorithm>
#include <cmath>

#include "semmap/core/format.hpp"

namespace semmap::occupancy {

std::optional<OptionError> BandProjectionOptions::Validate() const {
  if (!std::isfinite(h_min_m)) return OptionError{"h_min_m", "must be finite (got " + format_number(h_min_m) + ")"};
  if (!std::isfinite(h_max_m)) return OptionError{"h_max_m", "must be finite (got " + format_number(h_max_m) + ")"};
  if (!(h_min_m < h_max_m)) {
    return OptionError{"h_min_m", "must be below h_max_m (got h_min_m " + format_number(h_min_m) + " m, h_max_m " +
                                      format_number(h_max_m) + " m)"};
  }
  if (auto e = require_in_range("occupied_probability", occupied_probability, 0.5, 1.0)) return e;
  if (auto e = require_in_range("free_probability", free_probability, 0.0, 0.5)) return e;
  if (auto e = require_positive("end_band_m", end_band_m)) return e;
  return std::nullopt;
}

OccupancyGrid project_band(const VoxelOccupancyMap& map, const std::optional<Floor>& ground,
                           const BandProjectionOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("occupancy: " + e->field + ": " + e->rule);
  OccupancyGrid grid;
  const Eigen::Vector3i& size = map.size();
  const double res = map.resolution_m();
  grid.width = size.x();
  grid.height = size.y();
  grid.resolution_m = res;
  grid.origin_x_m = map.origin_m().x();
  grid.origin_y_m = map.origin_m().y();
  grid.cells.assign(static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height), OccupancyGrid::kUnknown);
  const float l_occupied = static_cast<float>(std::log(options.occupied_probability / (1.0 - options.occupied_probability)));
  const float l_free = static_cast<float>(std::log(options.free_probability / (1.0 - options.free_probability)));
  const double z0 = map.origin_m().z();
  for (int y = 0; y < size.y(); ++y) {
    for (int x = 0; x < size.x(); ++x) {
      // The voxels whose centres lie in the band above this column's floor, its bottom and top
      // parts, and the floor's own voxels (from 1.5 voxels below the floor up to the band).
      int z_first = 0, z_last = size.z() - 1, z_low_last = z_last, z_high_first = 0, z_floor = 0;
      if (ground) {
        const Eigen::Vector3d centre = map.voxel_centre_m({x, y, 0});
        const double floor_z = ground->floor_z_m(centre.x(), centre.y());
        // Heights are measured along the floor's normal; for a floor within a few degrees of level
        // that is the vertical distance divided by normal_up.z().
        const double scale = ground->plane.normal_up.z();
        const auto first_above = [&](double h_m) {
          return static_cast<int>(std::floor((floor_z + h_m / scale - z0) / res - 0.5)) + 1;
        };
        const auto last_below = [&](double h_m) {
          return static_cast<int>(std::ceil((floor_z + h_m / scale - z0) / res - 0.5)) - 1;
        };
        z_first = std::max(0, first_above(options.h_min_m));
        z_last = std::min(size.z() - 1, last_below(options.h_max_m));
        z_low_last = last_below(options.h_min_m + options.end_band_m + 1e-9);
        z_high_first = first_above(options.h_max_m - options.end_band_m - 1e-9);
        z_floor = std::max(0, first_above(-1.5 * res));
      }
      bool occupied = false, uncertain = false, low_free = false, high_free = !ground;
      for (int z = z_first; z <= z_last && !occupied; ++z) {
        const std::size_t i = map.index({x, y, z});
        if (!map.observed(i)) continue;
        const float l = map.log_odds(i);
        occupied = l >= l_occupied;
        uncertain = uncertain || l > 0.0f;
        low_free = low_free || (z <= z_low_last && l < l_free);
        high_free = high_free || (z >= z_high_first && l < l_free);
      }
      for (int z = z_floor; ground && z < z_first && !occupied && !low_free; ++z) {
        const std::size_t i = map.index({x, y, z});
        low_free = map.observed(i) && map.log_odds(i) > 0.0f;  // the floor was hit here
      }
      const bool seen_free = low_free && high_free && !uncertain;
      grid.at(x, y) = occupied ? OccupancyGrid::kOccupied : seen_free ? OccupancyGrid::kFree : OccupancyGrid::kUnknown;
    }
  }
  return grid;
}

}  // namespace semmap::occupancy
