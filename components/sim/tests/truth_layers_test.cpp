// The traversability truth: the true 2D map split into structure, rack goods and clutter layers.
#include <gtest/gtest.h>

#include "semmap/sim/outputs.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::sim {
namespace {

TEST(TruthLayers, SplitTheTrueMapByWhatTheBoxesAre) {
  const BuiltWorld built = build_world(read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/orkla_like.yaml"));
  const OccupancyGrid all = true_occupancy(built, 0.1);
  const OccupancyGrid structure = true_occupancy(built, 0.1, 0.1, 2.0, TrueLayer::kStructure);
  const OccupancyGrid goods = true_occupancy(built, 0.1, 0.1, 2.0, TrueLayer::kRackGoods);
  const OccupancyGrid clutter = true_occupancy(built, 0.1, 0.1, 2.0, TrueLayer::kClutter);
  std::size_t in_structure = 0, in_goods = 0, in_clutter = 0;
  for (std::size_t i = 0; i < all.cells.size(); ++i) {
    const bool s = structure.cells[i] == OccupancyGrid::kOccupied, g = goods.cells[i] == OccupancyGrid::kOccupied,
               c = clutter.cells[i] == OccupancyGrid::kOccupied;
    // Every layer is part of the whole map, and the free / unknown cells are the same.
    if (s || g || c) {
      EXPECT_EQ(all.cells[i], OccupancyGrid::kOccupied) << i;
    }
    if (all.cells[i] != OccupancyGrid::kOccupied) {
      EXPECT_EQ(structure.cells[i], all.cells[i]) << i;
    }
    in_structure += s;
    in_goods += g;
    in_clutter += c;
  }
  EXPECT_GT(in_structure, 1000u);
  EXPECT_GT(in_goods, 1000u);
  EXPECT_GT(in_clutter, 100u);
  // A wall cell (the south wall at y = 0), a rack pole and a floor pallet, each in its own layer.
  for (std::size_t i = 0; i < built.boxes.size(); ++i) {
    const Box& b = built.boxes[i];
    const auto cell = all.cell_at_m(b.center_m.head<2>());
    if (!cell || b.center_m.z() - b.half_size_m.z() >= 2.0) continue;
    const std::size_t k = all.index(cell->x(), cell->y());
    if (b.label == SurfaceLabel::kRackPole) {
      EXPECT_EQ(structure.cells[k], OccupancyGrid::kOccupied) << i;
    }
    if (b.label == SurfaceLabel::kWall) {
      EXPECT_EQ(structure.cells[k], OccupancyGrid::kOccupied) << i;
    }
    if (i >= built.structure_boxes_begin && built.world.structures[i - built.structure_boxes_begin].kind == "floor_pallet") {
      EXPECT_EQ(clutter.cells[k], OccupancyGrid::kOccupied) << i;
      EXPECT_TRUE(in_layer(built, i, TrueLayer::kClutter));
      EXPECT_FALSE(in_layer(built, i, TrueLayer::kStructure));
    }
    if (i >= built.structure_boxes_begin && built.world.structures[i - built.structure_boxes_begin].kind == "pole_like") {
      EXPECT_FALSE(in_layer(built, i, TrueLayer::kStructure));
      EXPECT_FALSE(in_layer(built, i, TrueLayer::kClutter));
      EXPECT_FALSE(in_layer(built, i, TrueLayer::kRackGoods));
    }
  }
}

}  // namespace
}  // namespace semmap::sim
