#include "semmap/occupancy/map_comparison.hpp"

#include <cmath>
#include <utility>

namespace semmap::occupancy {

std::int8_t reference_label(const OccupancyGrid& estimate, int x, int y, const OccupancyGrid& reference) {
  const Eigen::Vector2d centre = estimate.cell_centre_m(x, y);
  const double q = estimate.resolution_m / 4;
  const double c = std::cos(estimate.origin_yaw_rad), s = std::sin(estimate.origin_yaw_rad);
  bool occupied = false;
  for (const auto& [du, dv] : {std::pair{-q, -q}, std::pair{q, -q}, std::pair{-q, q}, std::pair{q, q}}) {
    const auto cell = reference.cell_at_m(centre + Eigen::Vector2d(c * du - s * dv, s * du + c * dv));
    const std::int8_t v = cell ? reference.at(cell->x(), cell->y()) : OccupancyGrid::kUnknown;
    if (v == OccupancyGrid::kUnknown) return OccupancyGrid::kUnknown;
    occupied = occupied || v >= 65;
  }
  return occupied ? OccupancyGrid::kOccupied : OccupancyGrid::kFree;
}

MapAgreement compare_maps(const OccupancyGrid& estimate, const OccupancyGrid& reference) {
  MapAgreement a;
  for (int y = 0; y < estimate.height; ++y) {
    for (int x = 0; x < estimate.width; ++x) {
      const std::int8_t e = estimate.at(x, y);
      if (e == OccupancyGrid::kUnknown) continue;
      const std::int8_t r = reference_label(estimate, x, y, reference);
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
          if (!estimate.contains(x + dx, y + dy)) continue;
          const std::int8_t v = reference_label(estimate, x + dx, y + dy, reference);
          nearby = v != OccupancyGrid::kUnknown && (v >= 65) == e_occupied;
        }
      }
      a.off_by_one_cell += nearby;
    }
  }
  return a;
}

}  // namespace semmap::occupancy
