#include "semmap/storage/storage_evaluation.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace semmap::storage {
namespace {

OccupancyGrid square_map(std::int8_t value) {
  OccupancyGrid g;
  g.resolution_m = 0.1;
  g.width = 100;
  g.height = 100;
  g.cells.assign(10000, value);
  return g;
}

// Cells whose centres are in [x0, x1) x [y0, y1) (m) set to value.
void fill(OccupancyGrid& g, double x0, double x1, double y0, double y1, std::int8_t value) {
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d c = g.cell_centre_m(x, y);
      if (c.x() >= x0 && c.x() < x1 && c.y() >= y0 && c.y() < y1) g.at(x, y) = value;
    }
  }
}

TEST(StorageEvaluation, CountsStorageOnStructureClutterAndFlows) {
  OccupancyGrid storage = square_map(OccupancyGrid::kFree);
  fill(storage, 3.0, 4.0, 4.0, 6.0, OccupancyGrid::kOccupied);  // 10 x 20 cells of storage
  const OccupancyGrid truth = square_map(OccupancyGrid::kFree);
  OccupancyGrid structure = square_map(OccupancyGrid::kFree);
  fill(structure, 3.0, 3.1, 0.0, 10.0, OccupancyGrid::kOccupied);  // a wall through the storage's first column
  OccupancyGrid clutter = square_map(OccupancyGrid::kFree);
  fill(clutter, 3.9, 4.0, 4.0, 4.5, OccupancyGrid::kOccupied);  // 5 cells, off the flow
  std::vector<Eigen::Vector2d> people;  // walking along y = 5.02 (inside the row of centres 5.05)
  for (double x = 0.01; x < 10.0; x += 0.1) people.emplace_back(x, 5.02);

  const OccupancyGrid goods = square_map(OccupancyGrid::kFree);
  const StorageEvaluation e = evaluate_storage(storage, truth, structure, goods, clutter, people, 0.45);
  EXPECT_EQ(e.storage_cells, 200u);
  EXPECT_EQ(e.on_flow, 90u);        // rows with centres 4.65 .. 5.45: within 0.45 m of the walked row (5.05)
  EXPECT_EQ(e.on_structure, 20u);
  EXPECT_EQ(e.on_clutter, 5u);
  EXPECT_EQ(e.unknown_in_truth, 0u);
  EXPECT_EQ(e.free_and_quiet, 200u - 90u - 11u - 5u);  // the wall's cells on the flow count once
  EXPECT_NEAR(e.free_and_quiet_share(), 94.0 / 200.0, 1e-12);
  EXPECT_NEAR(e.min_distance_to_flow_m, 0.0, 1e-6);  // storage covers the walked row
  EXPECT_NEAR(e.min_distance_to_structure_m, 0.0, 1e-9);
}

}  // namespace
}  // namespace semmap::storage
