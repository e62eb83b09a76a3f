#include "semmap/storage/storage_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "semmap/occupancy/map_comparison.hpp"

namespace semmap::storage {

double distance_to_polyline(const Eigen::Vector2d& p, const Polyline& line) {
  double best = std::numeric_limits<double>::infinity();
  if (line.size() == 1) return (p - line[0]).norm();
  for (std::size_t i = 1; i < line.size(); ++i) {
    const Eigen::Vector2d a = line[i - 1], ab = line[i] - a;
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    best = std::min(best, (p - (a + t * ab)).norm());
  }
  return best;
}

StorageEvaluation evaluate_storage(const OccupancyGrid& storage, const OccupancyGrid& truth_map,
                                   const OccupancyGrid& structure, const OccupancyGrid& clutter,
                                   const std::vector<Polyline>& flows_m, double flow_halfwidth_m) {
  StorageEvaluation e;
  e.cell_area_m2 = storage.resolution_m * storage.resolution_m;
  e.min_distance_to_flow_m = std::numeric_limits<double>::infinity();
  e.min_distance_to_structure_m = std::numeric_limits<double>::infinity();
  std::vector<Eigen::Vector2d> structure_cells_m;
  for (int y = 0; y < structure.height; ++y) {
    for (int x = 0; x < structure.width; ++x) {
      if (structure.at(x, y) >= 65) structure_cells_m.push_back(structure.cell_centre_m(x, y));
    }
  }
  for (int y = 0; y < storage.height; ++y) {
    for (int x = 0; x < storage.width; ++x) {
      if (storage.at(x, y) < 65) continue;
      ++e.storage_cells;
      const Eigen::Vector2d c = storage.cell_centre_m(x, y);
      const std::int8_t truth = occupancy::reference_label(storage, x, y, truth_map);
      const bool on_structure = occupancy::reference_label(storage, x, y, structure) == OccupancyGrid::kOccupied;
      const bool on_clutter = occupancy::reference_label(storage, x, y, clutter) == OccupancyGrid::kOccupied;
      double to_flow = std::numeric_limits<double>::infinity();
      for (const Polyline& f : flows_m) to_flow = std::min(to_flow, distance_to_polyline(c, f));
      e.min_distance_to_flow_m = std::min(e.min_distance_to_flow_m, to_flow);
      const bool on_flow = to_flow <= flow_halfwidth_m;
      e.on_structure += on_structure;
      e.on_clutter += on_clutter;
      e.on_flow += on_flow;
      e.unknown_in_truth += truth == OccupancyGrid::kUnknown;
      e.free_and_quiet += truth == OccupancyGrid::kFree && !on_structure && !on_clutter && !on_flow;
    }
  }
  // Nearest structure to any storage cell: only the storage region's boundary can be nearest, but
  // a brute force over storage x structure is too slow on a warehouse; use the structure cells
  // within a window around each storage cell instead.
  if (!structure_cells_m.empty() && e.storage_cells > 0) {
    const double window_m = 3.0;
    std::sort(structure_cells_m.begin(), structure_cells_m.end(),
              [](const Eigen::Vector2d& a, const Eigen::Vector2d& b) { return a.x() < b.x(); });
    for (int y = 0; y < storage.height; ++y) {
      for (int x = 0; x < storage.width; ++x) {
        if (storage.at(x, y) < 65) continue;
        const Eigen::Vector2d c = storage.cell_centre_m(x, y);
        auto it = std::lower_bound(structure_cells_m.begin(), structure_cells_m.end(), c.x() - window_m,
                                   [](const Eigen::Vector2d& a, double v) { return a.x() < v; });
        for (; it != structure_cells_m.end() && it->x() <= c.x() + window_m; ++it) {
          if (std::abs(it->y() - c.y()) <= window_m) e.min_distance_to_structure_m = std::min(e.min_distance_to_structure_m, (*it - c).norm());
        }
      }
    }
  }
  return e;
}

}  // namespace semmap::storage
