// The 2D occupancy grid type: indexing, cell centres and lookups, cropping, validation.
#include "semmap/core/occupancy_grid.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace semmap {
namespace {

TEST(OccupancyGrid, IndexBoundsAndCellCentres) {
  OccupancyGrid grid;
  grid.width = 4;
  grid.height = 3;
  grid.resolution_m = 0.5;
  grid.origin_x_m = 10;
  grid.origin_y_m = -2;
  grid.cells.assign(12, OccupancyGrid::kUnknown);
  EXPECT_EQ(grid.index(0, 0), 0u);
  EXPECT_EQ(grid.index(3, 0), 3u);
  EXPECT_EQ(grid.index(1, 2), 9u);  // row-major
  EXPECT_TRUE(grid.contains(3, 2));
  EXPECT_FALSE(grid.contains(4, 0));
  EXPECT_FALSE(grid.contains(0, 3));
  EXPECT_FALSE(grid.contains(-1, 0));
  EXPECT_EQ(grid.cell_centre_m(0, 0), Eigen::Vector2d(10.25, -1.75));
  EXPECT_EQ(grid.cell_centre_m(3, 2), Eigen::Vector2d(11.75, -0.75));
  grid.at(1, 2) = 100;
  EXPECT_EQ(grid.cells[9], 100);

  // Yaw turns the grid about its origin: +90 deg maps grid +x onto map +y.
  grid.origin_yaw_rad = M_PI / 2;
  const Eigen::Vector2d c = grid.cell_centre_m(1, 0);  // grid offset (0.75, 0.25)
  EXPECT_NEAR(c.x(), 10 - 0.25, 1e-12);
  EXPECT_NEAR(c.y(), -2 + 0.75, 1e-12);
}

TEST(OccupancyGrid, CellAtInvertsCellCentreWithYaw) {
  OccupancyGrid grid;
  grid.width = 7;
  grid.height = 5;
  grid.resolution_m = 0.1;
  grid.origin_x_m = -3;
  grid.origin_y_m = 4;
  grid.origin_yaw_rad = 0.7;
  grid.cells.assign(35, 0);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const auto cell = grid.cell_at_m(grid.cell_centre_m(x, y));
      ASSERT_TRUE(cell.has_value());
      EXPECT_EQ(*cell, Eigen::Vector2i(x, y));
    }
  }
  EXPECT_FALSE(grid.cell_at_m(grid.cell_centre_m(-1, 0)));
  EXPECT_FALSE(grid.cell_at_m(grid.cell_centre_m(7, 0)));
  EXPECT_FALSE(grid.cell_at_m(grid.cell_centre_m(0, 5)));
  EXPECT_FALSE(grid.cell_at_m(Eigen::Vector2d(1e300, -1e300)));
}

TEST(OccupancyGrid, CroppedToKnownKeepsTheKnownCellsWhereTheyWere) {
  OccupancyGrid grid;
  grid.width = 20;
  grid.height = 10;
  grid.resolution_m = 0.5;
  grid.origin_x_m = -3;
  grid.origin_y_m = 1;
  grid.cells.assign(200, OccupancyGrid::kUnknown);
  grid.at(5, 4) = OccupancyGrid::kOccupied;
  grid.at(8, 6) = OccupancyGrid::kFree;
  const OccupancyGrid cropped = cropped_to_known(grid, 2);
  EXPECT_EQ(cropped.width, 8);   // x 3..10
  EXPECT_EQ(cropped.height, 7);  // y 2..8
  EXPECT_DOUBLE_EQ(cropped.origin_x_m, -3 + 3 * 0.5);
  EXPECT_DOUBLE_EQ(cropped.origin_y_m, 1 + 2 * 0.5);
  EXPECT_EQ(cropped.at(2, 2), OccupancyGrid::kOccupied);
  EXPECT_EQ(cropped.at(5, 4), OccupancyGrid::kFree);
  EXPECT_EQ(cropped.cell_centre_m(2, 2), grid.cell_centre_m(5, 4));
  EXPECT_FALSE(cropped.Validate());
  // Nothing known: the grid as it was. A margin beyond the edge stops at the edge.
  OccupancyGrid unknown = grid;
  unknown.cells.assign(200, OccupancyGrid::kUnknown);
  EXPECT_EQ(cropped_to_known(unknown).width, 20);
  EXPECT_EQ(cropped_to_known(grid, 100).width, 20);
}

TEST(OccupancyGrid, ValidateReportsTheFirstInconsistency) {
  OccupancyGrid grid;
  EXPECT_FALSE(grid.Validate());  // empty is consistent
  grid.width = 2;
  grid.height = 2;
  grid.cells = {-1, 0, 100, 50};
  EXPECT_FALSE(grid.Validate());
  grid.cells.pop_back();
  ASSERT_TRUE(grid.Validate());
  EXPECT_EQ(grid.Validate()->field, "cells");
  grid.cells = {-1, 0, 101, 50};
  EXPECT_NE(grid.Validate()->rule.find("cell 2 is 101"), std::string::npos);
  grid.cells = {-2, 0, 0, 0};
  EXPECT_EQ(grid.Validate()->field, "cells");
  grid.cells = {0, 0, 0, 0};
  grid.resolution_m = 0;
  EXPECT_EQ(grid.Validate()->field, "resolution_m");
  grid.resolution_m = NAN;
  EXPECT_EQ(grid.Validate()->field, "resolution_m");
  grid.resolution_m = 0.1;
  grid.origin_yaw_rad = INFINITY;
  EXPECT_EQ(grid.Validate()->field, "origin");
  grid.origin_yaw_rad = 0;
  grid.width = -1;
  EXPECT_EQ(grid.Validate()->field, "width");
}

}  // namespace
}  // namespace semmap
