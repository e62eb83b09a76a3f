#include "semmap/storage/storage_finder.hpp"

#include <cmath>
#include <limits>

#include <gtest/gtest.h>

namespace semmap::storage {
namespace {

// A hall of width_m x height_m, 0.1 m cells, one cell of wall all round, free inside.
OccupancyGrid hall(double width_m, double height_m) {
  OccupancyGrid g;
  g.resolution_m = 0.1;
  g.width = static_cast<int>(std::lround(width_m / g.resolution_m));
  g.height = static_cast<int>(std::lround(height_m / g.resolution_m));
  g.cells.assign(static_cast<std::size_t>(g.width * g.height), OccupancyGrid::kFree);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (x == 0 || y == 0 || x == g.width - 1 || y == g.height - 1) g.at(x, y) = OccupancyGrid::kOccupied;
    }
  }
  return g;
}

// The smallest distance between the centre of a storage cell and the edge of a cell matching `blocked`.
template <class Blocked>
double min_gap_m(const OccupancyGrid& g, const StorageResult& r, Blocked&& blocked) {
  double best = std::numeric_limits<double>::infinity();
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (!r.storage[g.index(x, y)]) continue;
      for (int by = 0; by < g.height; ++by) {
        for (int bx = 0; bx < g.width; ++bx) {
          if (!blocked(bx, by)) continue;
          best = std::min(best, (g.cell_centre_m(x, y) - g.cell_centre_m(bx, by)).norm() - g.resolution_m / 2);
        }
      }
    }
  }
  return best;
}

std::size_t count(const std::vector<std::uint8_t>& mask) {
  std::size_t n = 0;
  for (std::uint8_t v : mask) n += v;
  return n;
}

// Issue 18: a huge map took 36 s and 6.1 GB; a grid over max_grid_cells is refused at once.
TEST(Storage, AGridOverTheCellLimitIsRefused) {
  ResourceLimits limits;
  limits.max_grid_cells = 100;
  try {
    find_storage(hall(2.0, 1.0), std::nullopt, {}, StorageOptions{}, limits);
    FAIL() << "a 200-cell grid passed a limit of 100";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "storage map: 20 x 10 = 200 cells, more than the limit max_grid_cells = 100");
  }
}

TEST(Storage, AnEmptyHallIsStorageUpToTheClearanceFromItsWalls) {
  const OccupancyGrid g = hall(12, 8);
  const StorageOptions options;
  const StorageResult r = find_storage(g, std::nullopt, {}, options);
  ASSERT_EQ(r.status, StorageStatus::kOk);
  ASSERT_EQ(r.regions.size(), 1u);
  EXPECT_FALSE(r.used_flow);
  ASSERT_EQ(r.notes.size(), 1u);  // says that traversability alone was used
  EXPECT_NE(r.notes[0].find("no flow data"), std::string::npos);
  // Every storage cell keeps the clearance from the walls (the cell's centre; cells are 0.1 m).
  EXPECT_GE(min_gap_m(g, r, [&](int x, int y) { return g.at(x, y) == OccupancyGrid::kOccupied; }),
            options.clearance_m - 0.05);
  // ... and the storage covers the hall inset by about the clearance: the inner hall is
  // 11.8 x 7.8 m; inset by 0.5 m it is 10.8 x 6.8 = 73.4 m2, less rounded corners and a cell of
  // discretisation all round (0.1 m x 35 m perimeter = 3.5 m2).
  EXPECT_GT(r.storage_area_m2, 73.4 - 4.5);
  EXPECT_LT(r.storage_area_m2, 73.4 + 0.5);
  EXPECT_NEAR(r.regions[0].area_m2, r.storage_area_m2, 1e-9);
  EXPECT_NEAR(r.regions[0].centroid_m.x(), 6.0, 0.05);
  EXPECT_NEAR(r.regions[0].centroid_m.y(), 4.0, 0.05);
  EXPECT_GE(r.regions[0].polygon_m.size(), 4u);
}

TEST(Storage, AnAisleTooNarrowForAPalletWithClearanceHasNoStorage) {
  // 2.3 m between walls (coop_like's aisles): a pallet (half-diagonal 0.72 m) with 0.5 m
  // clearance needs 2 x 1.22 = 2.44 m.
  const OccupancyGrid g = hall(20, 2.5);
  const StorageResult r = find_storage(g, std::nullopt, {}, {});
  EXPECT_EQ(r.storage_area_m2, 0.0);
  EXPECT_TRUE(r.regions.empty());
  EXPECT_NE(r.notes.back().find("no free place fits a pallet"), std::string::npos);
}

TEST(Storage, TheBusiestShareOfTheFloorIsKeptFreeWithClearance) {
  const OccupancyGrid g = hall(20, 10);
  // People walk along y = 5 (a 1 m wide band of flow cells); a few walk elsewhere, rarely.
  FlowInput flow;
  flow.cell_m = 1.0;
  for (double x = 0.5; x < 20; x += 1.0) {
    flow.locations.push_back({{x, 5.5}, 0.04});
    flow.locations.push_back({{x, 4.5}, 0.04});
  }
  flow.locations.push_back({{3.5, 8.5}, 0.001});
  StorageOptions options;
  options.busy_share = 0.10;  // the walked band is 2 m of ~9.8 m: ~20 % of the floor
  const StorageResult r = find_storage(g, flow, {}, options);
  ASSERT_TRUE(r.used_flow);
  EXPECT_DOUBLE_EQ(r.busy_intensity_threshold, 0.04);
  // Ties at the threshold are all busy: the whole band, 2 m x 19.8 m.
  EXPECT_NEAR(r.busy_area_m2, 2.0 * 19.8, 0.5);
  EXPECT_EQ(r.busy_locations_m.size(), 40u);
  EXPECT_GE(min_gap_m(g, r, [&](int x, int y) { return r.busy[g.index(x, y)] != 0; }), options.clearance_m - 0.05);
  // The quiet location is not busy, and storage is left on both sides of the band.
  EXPECT_GE(r.regions.size(), 2u);
  for (const StorageRegion& region : r.regions) EXPECT_GT(std::abs(region.centroid_m.y() - 5.0), 2.0);
}

TEST(Storage, NoBusyCellsWhereNobodyWasSeenWhateverTheShare) {
  const OccupancyGrid g = hall(10, 10);
  FlowInput flow;
  flow.locations.push_back({{5.5, 5.5}, 1.0});
  StorageOptions options;
  options.busy_share = 0.5;  // half the floor, but only one 1 m cell has people
  const StorageResult r = find_storage(g, flow, {}, options);
  EXPECT_NEAR(r.busy_area_m2, 1.0, 1e-9);
  EXPECT_EQ(r.busy_locations_m.size(), 1u);
}

TEST(Storage, ThePickAisleInFrontOfASlotStaysClear) {
  const OccupancyGrid g = hall(16, 12);
  PickSlot slot;
  slot.center_m = {8.0, 6.0, 0.0};
  slot.yaw_rad = 0.0;  // rack along x: the aisle is along y from the slot
  StorageOptions options;
  const StorageResult r = find_storage(g, std::nullopt, {slot}, options);
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      const Eigen::Vector2d c = g.cell_centre_m(x, y);
      const bool in_access = std::abs(c.x() - 8.0) <= 0.4 + options.slot_access_m &&
                             std::abs(c.y() - 6.0) <= 0.6 + options.slot_access_m;
      if (in_access) {
        EXPECT_EQ(r.storage[g.index(x, y)], 0) << x << "," << y;
      }
    }
  }
  EXPECT_GT(r.storage_area_m2, 40.0);
}

TEST(Storage, UnknownFloorIsNotStorage) {
  OccupancyGrid g = hall(12, 8);
  for (int y = 1; y < g.height - 1; ++y) {
    for (int x = 60; x < g.width - 1; ++x) g.at(x, y) = OccupancyGrid::kUnknown;
  }
  const StorageResult r = find_storage(g, std::nullopt, {}, {});
  EXPECT_GE(min_gap_m(g, r, [&](int x, int y) { return g.at(x, y) != OccupancyGrid::kFree; }), 0.45);
  for (const StorageRegion& region : r.regions) EXPECT_LT(region.centroid_m.x(), 6.0);
}

TEST(Storage, AMapWithoutFreeCellsSaysSo) {
  OccupancyGrid g = hall(4, 4);
  for (auto& c : g.cells) c = OccupancyGrid::kUnknown;
  const StorageResult r = find_storage(g, std::nullopt, {}, {});
  EXPECT_EQ(r.status, StorageStatus::kNoTraversableCells);
  EXPECT_EQ(count(r.storage), 0u);
  ASSERT_FALSE(r.notes.empty());
}

TEST(Storage, OptionsAreValidated) {
  StorageOptions o;
  EXPECT_FALSE(o.Validate());
  o.clearance_m = -1;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "clearance_m");
  o = {};
  o.busy_share = 1.5;
  EXPECT_EQ(o.Validate()->field, "busy_share");
  o = {};
  o.pallet_width_m = 0;
  EXPECT_EQ(o.Validate()->field, "pallet_width_m");
  EXPECT_THROW(find_storage(hall(4, 4), std::nullopt, {}, o), std::invalid_argument);
  OccupancyGrid broken = hall(4, 4);
  broken.cells.pop_back();
  EXPECT_THROW(find_storage(broken, std::nullopt, {}, {}), std::invalid_argument);
  FlowInput flow;
  flow.cell_m = 0;
  EXPECT_THROW(find_storage(hall(4, 4), flow, {}, {}), std::invalid_argument);
  o = {};
  o.clearance_m = INFINITY;
  EXPECT_EQ(o.Validate()->field, "clearance_m");
}

TEST(Storage, AnEmptyFlowMapIsNoFlowAndFarAwayInputsAreHarmless) {
  const OccupancyGrid g = hall(12, 8);
  FlowInput empty;
  const StorageResult r = find_storage(g, empty, {}, {});
  EXPECT_FALSE(r.used_flow);
  EXPECT_NE(r.notes.back().find("no locations"), std::string::npos);
  // A flow location and a pick-slot 1e12 m away touch no cell (and overflow nothing).
  FlowInput far;
  far.locations.push_back({{1e12, -1e12}, 1.0});
  PickSlot slot;
  slot.center_m = {1e12, 1e12, 0};
  const StorageResult f = find_storage(g, far, {slot}, {});
  EXPECT_TRUE(f.used_flow);
  EXPECT_EQ(f.busy_area_m2, 0.0);
  EXPECT_NEAR(f.storage_area_m2, find_storage(g, std::nullopt, {}, {}).storage_area_m2, 1e-9);
}

}  // namespace
}  // namespace semmap::storage
