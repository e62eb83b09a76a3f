#include "semmap/storage/storage_finder.hpp"
#include "semmap/storage/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <utility>
#include <vector>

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
  ASSERT_EQ(r.notes.size(), 2u);  // says that traversability alone was used, and that no paths were given
  EXPECT_NE(r.notes[0].find("no flow data"), std::string::npos);
  EXPECT_NE(r.notes[1].find("no robot paths"), std::string::npos);
  // No aisle: only the four corners, where no 4 m disc reaches: 4 x (1 - pi / 4) x r^2 = 3.4 m2
  // for r = 2 m, 4.2 m2 with the half cell each distance gives up (measured 4.24).
  EXPECT_GT(r.corridor_area_m2, 3.0);
  EXPECT_LT(r.corridor_area_m2, 4.5);
  EXPECT_EQ(r.tiles_dropped_for_reachability, 0u);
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
  for (auto [field, set] : std::vector<std::pair<std::string, double StorageOptions::*>>{
           {"open_floor_width_m", &StorageOptions::open_floor_width_m},
           {"path_clearance_m", &StorageOptions::path_clearance_m},
           {"robot_radius_m", &StorageOptions::robot_radius_m},
           {"min_cut_off_area_m2", &StorageOptions::min_cut_off_area_m2}}) {
    o = {};
    o.*set = -1;
    EXPECT_EQ(o.Validate()->field, field);
    o.*set = NAN;
    EXPECT_EQ(o.Validate()->field, field);
  }
}

TEST(Storage, AnEmptyFlowMapIsNoFlowAndFarAwayInputsAreHarmless) {
  const OccupancyGrid g = hall(12, 8);
  FlowInput empty;
  const StorageResult r = find_storage(g, empty, {}, {});
  EXPECT_FALSE(r.used_flow);
  EXPECT_NE(r.notes.front().find("no locations"), std::string::npos);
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

// Issue 20: storage was suggested on the floor the robot itself drove. Its path along the hall's
// middle keeps path_clearance_m (1 m) free either side; the rest of the hall stays storage.
TEST(Storage, TheFloorARobotDroveIsKeptClear) {
  const OccupancyGrid g = hall(20, 10);
  const RobotPath path = {{1.0, 5.0}, {10.0, 5.0}, {19.0, 5.0}};
  const StorageResult r = find_storage(g, std::nullopt, {}, {}, default_resource_limits(), {path});
  const StorageResult without = find_storage(g, std::nullopt, {}, {});
  ASSERT_FALSE(r.regions.empty());
  double nearest_m = INFINITY;
  for (int y = 0; y < g.height; ++y) {
    for (int x = 0; x < g.width; ++x) {
      if (!r.storage[g.index(x, y)]) continue;
      const Eigen::Vector2d p = g.cell_centre_m(x, y);
      const double along = std::clamp(p.x(), 1.0, 19.0);
      nearest_m = std::min(nearest_m, (p - Eigen::Vector2d(along, 5.0)).norm());
    }
  }
  EXPECT_GE(nearest_m, 1.0);  // the footprint's cells (centres) keep the 1 m
  EXPECT_LT(nearest_m, 1.2);  // ... and no more than a cell or two beyond it
  // 2 m of the hall's 9.8 m height given up along its length (less round the path's ends).
  EXPECT_NEAR(r.path_area_m2, 2.1 * 18 + M_PI, 1.5);
  EXPECT_LT(r.storage_area_m2, without.storage_area_m2 - 30);
  EXPECT_NE(r.notes.front().find("no flow data"), std::string::npos);  // and no "no robot paths"
  for (const std::string& note : r.notes) EXPECT_EQ(note.find("no robot paths"), std::string::npos) << note;
}

// An aisle 3.3 m wide fits a pallet with its clearance (2.44 m) but is for traffic: narrower than
// open_floor_width_m (4 m), so no storage; with the rule off, storage runs along its middle.
TEST(Storage, AnAisleNarrowerThanOpenFloorIsKeptClear) {
  const OccupancyGrid g = hall(30, 3.5);
  const StorageResult r = find_storage(g, std::nullopt, {}, {});
  EXPECT_EQ(r.storage_area_m2, 0.0);
  EXPECT_NEAR(r.corridor_area_m2, 29.8 * 3.3, 0.5);
  StorageOptions off;
  off.open_floor_width_m = 0;
  EXPECT_GT(find_storage(g, std::nullopt, {}, off).storage_area_m2, 10.0);
}

// Two rooms joined by a passage wide enough for a pallet with clearance (the aisle rule off), people
// busy in the middle of each room: storage in the passage would cut one room's floor off from the
// other's, so the region holding it is dropped. With the check off (no part ever counts), the
// passage holds storage.
TEST(Storage, StorageNeverCutsOffFloorARobotCouldReach) {
  OccupancyGrid g = hall(26, 10);
  for (int x = 100; x <= 160; ++x) {  // walls between x = 10 and 16 m but for a 2.8 m passage
    for (int y = 1; y < g.height - 1; ++y) {
      if (y < 36 || y > 63) g.at(x, y) = OccupancyGrid::kOccupied;
    }
  }
  FlowInput flow;  // people all over each room's middle
  for (double x : {2.5, 3.5, 4.5, 5.5, 6.5, 7.5, 18.5, 19.5, 20.5, 21.5, 22.5, 23.5}) {
    for (double y = 2.5; y < 8; y += 1.0) flow.locations.push_back({{x, y}, 0.01});
  }
  StorageOptions options;
  options.open_floor_width_m = 0;
  options.busy_share = 1.0;
  const auto passage_storage = [&](const StorageResult& r) {
    std::size_t cells = 0;
    for (int y = 0; y < g.height; ++y) {
      for (int x = 101; x < 160; ++x) cells += r.storage[g.index(x, y)];
    }
    return cells;
  };
  const StorageResult r = find_storage(g, flow, {}, options);
  EXPECT_GE(r.tiles_dropped_for_reachability, 1u);
  EXPECT_EQ(passage_storage(r), 0u);
  // The suggestion as it stands splits nothing, and the robot keeps the rooms' middles.
  const ReachabilityChange change = ReachabilityCheck(g, options.robot_radius_m, options.min_cut_off_area_m2).change(r.storage);
  EXPECT_FALSE(change.blocks());
  EXPECT_NEAR(r.reachable_with_storage_m2, change.reachable_after_m2, 1e-9);
  EXPECT_GT(r.reachable_with_storage_m2, 2 * 30.0);

  StorageOptions unchecked = options;
  unchecked.min_cut_off_area_m2 = 1e9;
  const StorageResult blocking = find_storage(g, flow, {}, unchecked);
  EXPECT_EQ(blocking.tiles_dropped_for_reachability, 0u);
  EXPECT_GT(passage_storage(blocking), 100u);
  EXPECT_TRUE(ReachabilityCheck(g, options.robot_radius_m, 1.0).change(blocking.storage).blocks());
}

}  // namespace
}  // namespace semmap::storage
