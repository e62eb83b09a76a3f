#include "semmap/declutter/declutter_evaluation.hpp"

#include <stdexcept>

#include "semmap/occupancy/map_comparison.hpp"

namespace semmap::declutter {

DeclutterEvaluation evaluate_declutter(const OccupancyGrid& input, const OccupancyGrid& decluttered,
                                       const OccupancyGrid& structure_truth, const OccupancyGrid& rack_goods_truth,
                                       const OccupancyGrid& clutter_truth) {
  if (input.width != decluttered.width || input.height != decluttered.height ||
      input.resolution_m != decluttered.resolution_m || input.origin_x_m != decluttered.origin_x_m ||
      input.origin_y_m != decluttered.origin_y_m || input.origin_yaw_rad != decluttered.origin_yaw_rad) {
    throw std::invalid_argument("evaluate_declutter: the decluttered map's geometry differs from the input's");
  }
  DeclutterEvaluation e;
  for (int y = 0; y < input.height; ++y) {
    for (int x = 0; x < input.width; ++x) {
      if (input.at(x, y) < 65) continue;
      const bool removed = decluttered.at(x, y) < 65;
      const bool structure = occupancy::reference_label(input, x, y, structure_truth) == OccupancyGrid::kOccupied;
      const bool goods = occupancy::reference_label(input, x, y, rack_goods_truth) == OccupancyGrid::kOccupied;
      const bool clutter = occupancy::reference_label(input, x, y, clutter_truth) == OccupancyGrid::kOccupied;
      if (structure && !goods && !clutter) {
        ++e.structure_cells;
        e.structure_kept += !removed;
      } else if (goods && !structure && !clutter) {
        ++e.goods_cells;
        e.goods_removed += removed;
      } else if (clutter && !structure && !goods) {
        ++e.clutter_cells;
        e.clutter_removed += removed;
      } else {
        ++e.other_cells;
        e.other_removed += removed;
      }
    }
  }
  return e;
}

namespace {

// Whether grid has an occupied cell within slack (Chebyshev) of (x, y).
bool occupied_near(const OccupancyGrid& grid, int x, int y, int slack) {
  for (int dy = -slack; dy <= slack; ++dy) {
    for (int dx = -slack; dx <= slack; ++dx) {
      if (grid.contains(x + dx, y + dy) && grid.at(x + dx, y + dy) >= 65) return true;
    }
  }
  return false;
}

}  // namespace

PlanEvaluation evaluate_against_plan(const OccupancyGrid& input, const OccupancyGrid& decluttered,
                                     const OccupancyGrid& empty_plan, int slack_cells) {
  if (input.width != decluttered.width || input.height != decluttered.height || input.width != empty_plan.width ||
      input.height != empty_plan.height) {
    throw std::invalid_argument("evaluate_against_plan: the input, decluttered and empty plan differ in size");
  }
  if (slack_cells < 0) throw std::invalid_argument("evaluate_against_plan: slack_cells must be >= 0");
  PlanEvaluation e;
  for (int y = 0; y < input.height; ++y) {
    for (int x = 0; x < input.width; ++x) {
      if (input.at(x, y) < 65) continue;
      if (empty_plan.at(x, y) >= 65) {
        ++e.structure_cells;
        e.structure_kept += occupied_near(decluttered, x, y, slack_cells);
      } else if (!occupied_near(empty_plan, x, y, slack_cells)) {
        ++e.clutter_cells;
        e.clutter_removed += decluttered.at(x, y) < 65;
      }
    }
  }
  return e;
}

}  // namespace semmap::declutter
