#pragma once
// Decluttering against a simulated warehouse's truth (ground_truth/structure.yaml, rack_goods.yaml
// and clutter.yaml of `semmap simulate`): of the input's occupied cells on clutter, the share
// removed; of those on structure (walls, rack poles and beams), the share kept; of those on the
// goods stored on racks, the share removed (reported: goods come and go inside a rack's footprint,
// so neither answer is wrong for navigation). Maps in the truth's frame (`semmap occupancy
// --align-to`, or the simulator's own map.yaml).

#include <cstddef>

#include "semmap/core/occupancy_grid.hpp"

namespace semmap::declutter {

struct DeclutterEvaluation {
  std::size_t structure_cells = 0;   // occupied in the input, structure in the truth (and no other layer)
  std::size_t structure_kept = 0;
  std::size_t goods_cells = 0;       // occupied in the input, rack goods in the truth (and no other layer)
  std::size_t goods_removed = 0;
  std::size_t clutter_cells = 0;     // occupied in the input, clutter in the truth (and no other layer)
  std::size_t clutter_removed = 0;
  std::size_t other_cells = 0;       // no layer (pole-like structure, people, noise) or several
  std::size_t other_removed = 0;
  double clutter_removed_share() const { return share(clutter_removed, clutter_cells); }
  double structure_kept_share() const { return share(structure_kept, structure_cells); }
  double goods_removed_share() const { return share(goods_removed, goods_cells); }
  static double share(std::size_t a, std::size_t b) { return b ? static_cast<double>(a) / static_cast<double>(b) : 0.0; }
};

// input and decluttered: same geometry (cells >= 65 occupied). Throws std::invalid_argument when
// their geometries differ.
DeclutterEvaluation evaluate_declutter(const OccupancyGrid& input, const OccupancyGrid& decluttered,
                                       const OccupancyGrid& structure_truth, const OccupancyGrid& rack_goods_truth,
                                       const OccupancyGrid& clutter_truth);

// Decluttering against a floor plan drawn empty and furnished (the shared furnished_plans set): the
// empty plan's occupied cells are the structure, what the furnished plan adds is clutter.
struct PlanEvaluation {
  std::size_t structure_cells = 0;  // occupied in the input and in the empty plan
  std::size_t structure_kept = 0;   // ... with an occupied decluttered cell within slack_cells
  std::size_t clutter_cells = 0;    // occupied in the input, no empty-plan cell within slack_cells
  std::size_t clutter_removed = 0;  // ... free in the decluttered map
  double structure_kept_share() const { return DeclutterEvaluation::share(structure_kept, structure_cells); }
  double clutter_removed_share() const { return DeclutterEvaluation::share(clutter_removed, clutter_cells); }
};

// input (the furnished plan), decluttered and empty_plan: same width and height (cells >= 65
// occupied). slack_cells (Chebyshev) forgives a wall redrawn a cell off between the two drawings.
// Throws std::invalid_argument when the sizes differ or slack_cells < 0.
PlanEvaluation evaluate_against_plan(const OccupancyGrid& input, const OccupancyGrid& decluttered,
                                     const OccupancyGrid& empty_plan, int slack_cells = 1);

}  // namespace semmap::declutter
