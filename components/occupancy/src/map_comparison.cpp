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
      if (e_occupied == r_occupied) {
        ++a.agree;
        continue;
      }
      if (e_occupied) ++a.free_as_occupied;
      else ++a.occupied_as_free;
      bool nearby = false;
      for (int dy = -1; dy <= 1 && !nearby; ++dy) {
        for (int dx = -1; dx <= 1 && !nearby; ++dx) {
          const auto n = reference.cell_at_m(estimate.cell_centre_m(x, y) +
                                             Eigen::Vector2d(dx, dy) * estimate.resolution_m);
          if (!n) continue;
          const std::int8_t v = reference.at(n->x(), n->y());
          nearby = v != OccupancyGrid::kUnknown && (v >= 65) == e_occupied;
        }
      }
      a.off_by_one_cell += nearby;
    }
  }
  return a;
}

}  // namespace semmap::occupancy
