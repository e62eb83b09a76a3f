#include "semmap/declutter/declutter_evaluation.hpp"

#include <gtest/gtest.h>

namespace semmap::declutter {
namespace {

OccupancyGrid blank() {
  OccupancyGrid g;
  g.resolution_m = 0.1;
  g.width = 20;
  g.height = 10;
  g.cells.assign(200, OccupancyGrid::kFree);
  return g;
}

TEST(DeclutterEvaluation, CountsKeptStructureAndRemovedClutter) {
  OccupancyGrid input = blank(), structure = blank(), goods = blank(), clutter = blank();
  for (int x = 0; x < 20; ++x) {  // a wall along row 0, in the input and the truth
    input.at(x, 0) = OccupancyGrid::kOccupied;
    structure.at(x, 0) = OccupancyGrid::kOccupied;
  }
  for (int x = 5; x < 9; ++x) {  // a pallet of 4 cells on row 5
    input.at(x, 5) = OccupancyGrid::kOccupied;
    clutter.at(x, 5) = OccupancyGrid::kOccupied;
  }
  input.at(15, 8) = OccupancyGrid::kOccupied;  // a person: no layer
  input.at(12, 3) = goods.at(12, 3) = OccupancyGrid::kOccupied;  // goods on a rack, kept
  input.at(13, 3) = goods.at(13, 3) = OccupancyGrid::kOccupied;  // ... and removed
  OccupancyGrid out = input;
  out.at(3, 0) = OccupancyGrid::kFree;   // one wall cell lost
  out.at(5, 5) = out.at(6, 5) = out.at(7, 5) = OccupancyGrid::kFree;  // 3 of 4 clutter cells removed
  out.at(15, 8) = OccupancyGrid::kFree;
  out.at(13, 3) = OccupancyGrid::kFree;
  const DeclutterEvaluation e = evaluate_declutter(input, out, structure, goods, clutter);
  EXPECT_EQ(e.structure_cells, 20u);
  EXPECT_EQ(e.structure_kept, 19u);
  EXPECT_EQ(e.clutter_cells, 4u);
  EXPECT_EQ(e.clutter_removed, 3u);
  EXPECT_EQ(e.other_cells, 1u);
  EXPECT_EQ(e.other_removed, 1u);
  EXPECT_DOUBLE_EQ(e.structure_kept_share(), 0.95);
  EXPECT_DOUBLE_EQ(e.clutter_removed_share(), 0.75);
  EXPECT_EQ(e.goods_cells, 2u);
  EXPECT_EQ(e.goods_removed, 1u);
  EXPECT_DOUBLE_EQ(e.goods_removed_share(), 0.5);
  OccupancyGrid other_geometry = out;
  other_geometry.origin_x_m = 1;
  EXPECT_THROW(evaluate_declutter(input, other_geometry, structure, goods, clutter), std::invalid_argument);
}

TEST(PlanEvaluation, WallsKeptWithinOneCellAndClutterAwayFromWalls) {
  OccupancyGrid input = blank(), empty_plan = blank();
  for (int x = 0; x < 10; ++x) input.at(x, 5) = empty_plan.at(x, 5) = OccupancyGrid::kOccupied;  // a wall
  input.at(2, 2) = input.at(3, 2) = OccupancyGrid::kOccupied;  // a desk's edge, 3 cells off the wall
  input.at(4, 6) = OccupancyGrid::kOccupied;  // touches the wall: neither structure nor clutter
  OccupancyGrid out = input;
  for (int x = 0; x < 5; ++x) {  // redrawn one row up: kept within the slack
    out.at(x, 5) = OccupancyGrid::kFree;
    out.at(x, 6) = OccupancyGrid::kOccupied;
  }
  for (int x = 7; x < 10; ++x) out.at(x, 5) = OccupancyGrid::kFree;  // the wall's end removed
  out.at(2, 2) = OccupancyGrid::kFree;
  const PlanEvaluation e = evaluate_against_plan(input, out, empty_plan);
  EXPECT_EQ(e.structure_cells, 10u);
  EXPECT_EQ(e.structure_kept, 8u);  // x = 7 still has x = 6 beside it; x = 8 and 9 have nothing
  EXPECT_EQ(e.clutter_cells, 2u);
  EXPECT_EQ(e.clutter_removed, 1u);
  EXPECT_DOUBLE_EQ(e.structure_kept_share(), 0.8);
  EXPECT_DOUBLE_EQ(e.clutter_removed_share(), 0.5);
  // Without slack the redrawn half is lost and the touching cell becomes clutter.
  const PlanEvaluation strict = evaluate_against_plan(input, out, empty_plan, 0);
  EXPECT_EQ(strict.structure_kept, 2u);  // x = 5 and 6
  EXPECT_EQ(strict.clutter_cells, 3u);
}

TEST(PlanEvaluation, RefusesGridsOfDifferentSizesAndNegativeSlack) {
  OccupancyGrid small = blank();
  small.width = 10;
  small.cells.assign(100, OccupancyGrid::kFree);
  EXPECT_THROW(evaluate_against_plan(blank(), blank(), small), std::invalid_argument);
  EXPECT_THROW(evaluate_against_plan(blank(), blank(), blank(), -1), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::declutter
