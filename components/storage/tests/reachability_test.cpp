#include "semmap/storage/reachability.hpp"
#include "semmap/storage/robot_paths.hpp"

#include <gtest/gtest.h>

namespace semmap::storage {
namespace {

// A corridor 20 x 3 m (0.1 m cells), walls on its long sides only; beyond its ends is outside the grid.
OccupancyGrid corridor() {
  OccupancyGrid g;
  g.resolution_m = 0.1;
  g.width = 200;
  g.height = 30;
  g.cells.assign(200 * 30, OccupancyGrid::kFree);
  for (int x = 0; x < 200; ++x) g.at(x, 0) = g.at(x, 29) = OccupancyGrid::kOccupied;
  return g;
}

TEST(Reachability, AnObstacleAcrossTheCorridorSplitsIt) {
  const OccupancyGrid g = corridor();
  const ReachabilityCheck check(g, 0.5, 1.0);
  std::vector<std::uint8_t> across(g.cells.size(), 0);
  for (int y = 1; y < 29; ++y) across[g.index(60, y)] = 1;  // a line of pallets at x = 6 m
  const ReachabilityChange c = check.change(across);
  EXPECT_TRUE(c.blocks());
  EXPECT_EQ(c.pieces_split, 1u);
  // The smaller side is cut off: a standable cell's centre is more than 5 cells from every obstacle
  // cell's centre (the grid's edge counts as obstacles at x = -1): columns 5..54, rows 6..23.
  EXPECT_NEAR(c.cut_off_m2, 50 * 18 * 0.01, 1e-9);
  EXPECT_GT(c.reachable_before_m2, c.reachable_after_m2);
}

TEST(Reachability, AnObstacleAlongAWallLeavesTheWayOpen) {
  const OccupancyGrid g = corridor();
  const ReachabilityCheck check(g, 0.5, 1.0);
  std::vector<std::uint8_t> aside(g.cells.size(), 0);
  for (int x = 50; x < 70; ++x) {
    for (int y = 1; y < 10; ++y) aside[g.index(x, y)] = 1;  // 0.9 m deep against the wall: 2 m stay
  }
  const ReachabilityChange c = check.change(aside);
  EXPECT_FALSE(c.blocks());
  EXPECT_EQ(c.cut_off_m2, 0.0);
  // A robot of 1 m radius no longer fits past it: rows 10..28 are free, and none is more than 10
  // cells from both row 9 and the wall at row 29.
  EXPECT_TRUE(ReachabilityCheck(g, 1.0, 1.0).change(aside).blocks());
}

TEST(Reachability, APocketSmallerThanTheMinimumIsNotCountedAndBadInputIsRefused) {
  const OccupancyGrid g = corridor();
  std::vector<std::uint8_t> near_end(g.cells.size(), 0);
  for (int y = 1; y < 29; ++y) near_end[g.index(12, y)] = 1;  // cuts off 0.55..0.65 m: a sliver
  EXPECT_FALSE(ReachabilityCheck(g, 0.5, 1.0).change(near_end).blocks());
  EXPECT_THROW(ReachabilityCheck(g, 0.5, 1.0).change(std::vector<std::uint8_t>(5, 0)), std::invalid_argument);
  EXPECT_THROW(ReachabilityCheck(g, -0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(ReachabilityCheck(g, 0.5, NAN), std::invalid_argument);
}

TEST(RobotPaths, InterleavedRobotsBecomeOnePathEach) {
  std::vector<Eigen::Vector2d> positions;
  for (int i = 0; i < 5; ++i) {
    positions.emplace_back(i, 0.0);
    positions.emplace_back(i, 10.0);
  }
  const auto paths = robot_paths(positions);
  ASSERT_EQ(paths.size(), 2u);
  EXPECT_EQ(paths[0].size(), 5u);
  EXPECT_EQ(paths[1].size(), 5u);
  EXPECT_DOUBLE_EQ(paths[1].back().y(), 10.0);
}

}  // namespace
}  // namespace semmap::storage
