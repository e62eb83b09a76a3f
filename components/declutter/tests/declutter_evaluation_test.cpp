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

}  // namespace
}  // namespace semmap::declutter
