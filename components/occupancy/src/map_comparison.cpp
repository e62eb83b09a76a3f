#include "semmap/occupancy/map_comparison.hpp"

namespace semmap::occupancy {

MapAgreement compare_maps(const OccupancyGrid& estimate, const OccupancyGrid& reference) {
  MapAgreement a;
  for (int y = 0; y < estimate.height; ++y) {
    for (int x = 0; x < estimate.width; ++x) {
      const std::int8_t e = estimate.at(x, y);
      if (e == OccupancyGrid::kUnknown) continue;
      const auto cell = reference.cell_at_m(estimate.cell_centre_m(x, y));
      const std::int8_t r = cell ? reference.at(cell->x(), cell->y()) : OccupancyGrid::kUnknown;
      if (r == OccupancyGrid::kUnknown) {
        ++a.unknown_in_reference;
        continue;
      }
      const bool e_occupied = e >= 65, r_occupied = r >= 65;
      ++a.compared;
      if (e_occupied == r_occupied) ++a.agree;
      else if (e_occupied) ++a.free_as_occupied;
      else ++a.occupied_as_free;
    }
  }
  return a;
}

}  // namespace semmap::occupancy
