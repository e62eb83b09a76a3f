// ROSE on synthetic warehouses with known structure and clutter (tests/synthetic_warehouse.hpp),
// its invariants, and what it does with degenerate input.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <stdexcept>

#include "semmap/declutter/declutter.hpp"
#include "synthetic_warehouse.hpp"
#include "../../core/tests/peak_rss.hpp"

namespace semmap::declutter {
namespace {

double axis_error_deg(double a_rad, double b_rad) {
  double d = std::fmod(std::abs(a_rad - b_rad), M_PI);
  d = std::min(d, M_PI - d);
  return d * 180.0 / M_PI;
}

// Degrees from `expected_rad` to the nearest reported direction (180 when none).
double nearest_direction_error_deg(const DeclutterResult& r, double expected_rad) {
  double best = 180;
  for (double d : r.directions_rad) best = std::min(best, axis_error_deg(d, expected_rad));
  return best;
}

struct Outcome {
  double clutter_removed = 0;  // share of clutter cells removed
  double structure_kept = 0;   // share of structure cells kept
};

Outcome outcome(const testing::SyntheticWarehouse& w, const DeclutterResult& r) {
  std::size_t clutter_removed = 0, structure_removed = 0;
  for (std::size_t i = 0; i < r.removed.size(); ++i) {
    clutter_removed += r.removed[i] && w.is_clutter[i];
    structure_removed += r.removed[i] && w.is_structure[i];
  }
  return {double(clutter_removed) / double(w.clutter_cells), 1.0 - double(structure_removed) / double(w.structure_cells)};
}

// What every result must satisfy: geometry kept, only occupied cells removed (and made free),
// score NaN exactly off the occupied cells and in [0, 1] with maximum 1 on them, removed exactly
// where the score is below the threshold.
void expect_invariants(const OccupancyGrid& in, const DeclutterResult& r, const RoseOptions& o = {}) {
  ASSERT_EQ(r.status, DeclutterStatus::kOk);
  EXPECT_EQ(r.decluttered.width, in.width);
  EXPECT_EQ(r.decluttered.height, in.height);
  EXPECT_EQ(r.decluttered.resolution_m, in.resolution_m);
  EXPECT_EQ(r.decluttered.origin_x_m, in.origin_x_m);
  EXPECT_EQ(r.decluttered.origin_y_m, in.origin_y_m);
  EXPECT_EQ(r.decluttered.origin_yaw_rad, in.origin_yaw_rad);
  ASSERT_EQ(r.score.size(), in.cells.size());
  ASSERT_EQ(r.removed.size(), in.cells.size());
  std::size_t occupied = 0, removed = 0, mismatches = 0;
  float max_score = 0;
  for (std::size_t i = 0; i < in.cells.size(); ++i) {
    const bool is_occupied = in.cells[i] >= o.occupied_min_percent;
    occupied += is_occupied;
    removed += r.removed[i];
    if (!is_occupied) {
      mismatches += !std::isnan(r.score[i]) || r.removed[i] || r.decluttered.cells[i] != in.cells[i];
      continue;
    }
    mismatches += !(r.score[i] >= 0 && r.score[i] <= 1);
    max_score = std::max(max_score, r.score[i]);
    mismatches += bool(r.removed[i]) != (r.score[i] < r.threshold);
    mismatches += r.decluttered.cells[i] != (r.removed[i] ? OccupancyGrid::kFree : in.cells[i]);
  }
  EXPECT_EQ(mismatches, 0u);
  EXPECT_EQ(r.occupied_cells, occupied);
  EXPECT_EQ(r.removed_cells, removed);
  EXPECT_FLOAT_EQ(max_score, 1.0f);
  for (double d : r.directions_rad) {
    EXPECT_GE(d, 0);
    EXPECT_LT(d, M_PI);
  }
}

// Measured (default options, the fixed 0.18): directions within 0.002 deg; clutter removed 92.8 %
// (0 deg) and 96.2 % (30 deg); structure kept 100.0 % and 99.7 % (the mixture's 0.251 and 0.162:
// 99.0 / 94.8 % removed, 100.0 / 99.9 % kept). The bounds leave room for other seeds and
// small method changes but fail when a direction is off by a bin, when the band misses the
// structure (structure kept drops far below 98 %) or when the threshold stops splitting (clutter
// removed drops towards 0).
TEST(DeclutterSynthetic, RectilinearWarehouseDirectionsAndClutter) {
  const auto w = testing::make_warehouse(0.0, 120, 1);
  ASSERT_GT(w.clutter_cells, 5000u);
  const DeclutterResult r = declutter(w.grid);
  expect_invariants(w.grid, r);
  ASSERT_EQ(r.directions_rad.size(), 2u);
  EXPECT_LT(nearest_direction_error_deg(r, 0.0), 0.2);
  EXPECT_LT(nearest_direction_error_deg(r, M_PI / 2), 0.2);
  EXPECT_FALSE(r.threshold_automatic);  // the fixed filter_level by default
  EXPECT_EQ(r.threshold, RoseOptions{}.filter_level);
  const Outcome o = outcome(w, r);
  std::printf("[ measured ] %s: threshold %.3f, clutter removed %.1f %%, structure kept %.1f %%\n",
              ::testing::UnitTest::GetInstance()->current_test_info()->name(), r.threshold, 100 * o.clutter_removed,
              100 * o.structure_kept);
  EXPECT_GT(o.clutter_removed, 0.90);
  EXPECT_GT(o.structure_kept, 0.98);
}

// The mixture's threshold (automatic_threshold), where clutter is plentiful (the synthetic
// warehouse: 120 blobs): it lies between the two means and splits as well as the fixed one.
TEST(DeclutterSynthetic, AutomaticThresholdSplitsBetweenTheMeansWhereClutterIsPlentiful) {
  const auto w = testing::make_warehouse(0.0, 120, 1);
  RoseOptions options;
  options.automatic_threshold = true;
  const DeclutterResult r = declutter(w.grid, options);
  expect_invariants(w.grid, r, options);
  EXPECT_TRUE(r.threshold_automatic);
  EXPECT_TRUE(r.threshold_between_means);
  const Outcome o = outcome(w, r);
  std::printf("[ measured ] %s: threshold %.3f, clutter removed %.1f %%, structure kept %.1f %%\n",
              ::testing::UnitTest::GetInstance()->current_test_info()->name(), r.threshold, 100 * o.clutter_removed,
              100 * o.structure_kept);
  EXPECT_GT(o.clutter_removed, 0.90);
  EXPECT_GT(o.structure_kept, 0.98);
}

TEST(DeclutterSynthetic, RotatedWarehouseDirectionsAndClutter) {
  const auto w = testing::make_warehouse(30.0 * M_PI / 180, 120, 2);
  const DeclutterResult r = declutter(w.grid);
  expect_invariants(w.grid, r);
  ASSERT_EQ(r.directions_rad.size(), 2u);
  EXPECT_LT(nearest_direction_error_deg(r, 30.0 * M_PI / 180), 0.2);
  EXPECT_LT(nearest_direction_error_deg(r, 120.0 * M_PI / 180), 0.2);
  const Outcome o = outcome(w, r);
  std::printf("[ measured ] %s: threshold %.3f, clutter removed %.1f %%, structure kept %.1f %%\n",
              ::testing::UnitTest::GetInstance()->current_test_info()->name(), r.threshold, 100 * o.clutter_removed,
              100 * o.structure_kept);
  EXPECT_GT(o.clutter_removed, 0.90);
  EXPECT_GT(o.structure_kept, 0.98);
}

// The convention: walls along the map's x axis are direction 0 (not pi / 2, where their spectrum
// lies), and a grid whose origin is rotated reports map-frame directions.
TEST(DeclutterSynthetic, HorizontalWallsAreDirectionZeroInTheMapFrame) {
  OccupancyGrid grid;
  grid.width = 300;
  grid.height = 200;
  grid.cells.assign(300 * 200, OccupancyGrid::kFree);
  for (int wall = 0; wall < 5; ++wall) {
    for (int x = 20; x < 280; ++x) {
      grid.at(x, 20 + 40 * wall) = OccupancyGrid::kOccupied;
      grid.at(x, 21 + 40 * wall) = OccupancyGrid::kOccupied;
    }
  }
  const DeclutterResult r = declutter(grid);
  expect_invariants(grid, r);
  ASSERT_FALSE(r.directions_rad.empty());
  EXPECT_LT(axis_error_deg(r.directions_rad.front(), 0.0), 0.2) << r.directions_rad.front();

  grid.origin_yaw_rad = 0.3;
  const DeclutterResult rotated = declutter(grid);
  ASSERT_FALSE(rotated.directions_rad.empty());
  EXPECT_LT(axis_error_deg(rotated.directions_rad.front(), 0.3), 0.2) << rotated.directions_rad.front();
}

TEST(DeclutterSynthetic, FixedThresholdIsTheFilterLevel) {
  const auto w = testing::make_warehouse(0.0, 60, 3);
  RoseOptions options;
  options.automatic_threshold = false;
  options.filter_level = 0.18;
  const DeclutterResult r = declutter(w.grid, options);
  expect_invariants(w.grid, r, options);
  EXPECT_FALSE(r.threshold_automatic);
  EXPECT_FALSE(r.mixture.has_value());
  EXPECT_EQ(r.threshold, 0.18);
  EXPECT_EQ(r.timings.gmm_ms, 0.0);
  // Everything goes at filter level 1 except the cells of maximum score.
  options.filter_level = 1.0;
  const DeclutterResult all = declutter(w.grid, options);
  EXPECT_GT(all.removed_cells, all.occupied_cells * 99 / 100);
  EXPECT_LT(all.removed_cells, all.occupied_cells);
}

TEST(DeclutterDegenerate, EmptyAndUnknownGridsHaveNothingToScore) {
  OccupancyGrid empty;
  empty.width = 0;
  empty.height = 0;
  const DeclutterResult e = declutter(empty);
  EXPECT_EQ(e.status, DeclutterStatus::kNoOccupiedCells);
  EXPECT_TRUE(e.score.empty());
  EXPECT_TRUE(std::isnan(e.threshold));

  OccupancyGrid unknown;
  unknown.width = 40;
  unknown.height = 30;
  unknown.cells.assign(40 * 30, OccupancyGrid::kUnknown);
  const DeclutterResult u = declutter(unknown);
  EXPECT_EQ(u.status, DeclutterStatus::kNoOccupiedCells);
  EXPECT_EQ(u.decluttered.cells, unknown.cells);
  EXPECT_EQ(u.removed_cells, 0u);
  EXPECT_TRUE(std::all_of(u.score.begin(), u.score.end(), [](float s) { return std::isnan(s); }));
  EXPECT_TRUE(u.directions_rad.empty());
}

// One occupied cell has a flat magnitude spectrum: no orientation stands out, so there are no
// directions and nothing is removed.
TEST(DeclutterDegenerate, ASingleCellHasNoDominantDirection) {
  OccupancyGrid grid;
  grid.width = 64;
  grid.height = 64;
  grid.cells.assign(64 * 64, OccupancyGrid::kFree);
  grid.at(20, 30) = OccupancyGrid::kOccupied;
  const DeclutterResult r = declutter(grid);
  EXPECT_EQ(r.status, DeclutterStatus::kNoDominantDirections);
  EXPECT_TRUE(r.directions_rad.empty());
  EXPECT_EQ(r.removed_cells, 0u);
  EXPECT_EQ(r.decluttered.cells, grid.cells);
  EXPECT_EQ(r.occupied_cells, 1u);
}

// Issue 18: a 40000 x 1 grid made the DFT square 40000 x 40000 (12.8 GB). Refused before any
// allocation, in a child whose peak memory is measured.
TEST(DeclutterDegenerate, AGridWhoseDftSquareExceedsTheLimitIsRefusedWithBoundedMemory) {
  OccupancyGrid grid;
  grid.width = 40000;
  grid.height = 1;
  grid.resolution_m = 100.0;
  grid.cells.assign(40000, OccupancyGrid::kFree);
  grid.at(7, 0) = OccupancyGrid::kOccupied;
  const semmap::testing::ChildOutcome outcome = semmap::testing::run_in_child([&] { declutter(grid); });
  ASSERT_TRUE(outcome.threw()) << outcome.exit_code;
  EXPECT_EQ(outcome.message,
            "declutter: the grid is 40000 x 1 cells; its DFT works on a square of 40000 x 40000 = 1600000000 cells, more "
            "than the limit max_grid_cells = 100000000");
  EXPECT_LT(outcome.peak_rss_mb(), 300.0);
  std::printf("[ measured ] declutter 40000 x 1: refused in %.3f s, peak RSS %.0f MB\n", outcome.wall_s,
              outcome.peak_rss_mb());
}

TEST(DeclutterDegenerate, InvalidGridOrOptionsAreRejectedByName) {
  OccupancyGrid bad;
  bad.width = 10;
  bad.height = 10;
  bad.cells.assign(99, OccupancyGrid::kFree);
  try {
    declutter(bad);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("cells"), std::string::npos) << e.what();
  }
  OccupancyGrid good;
  good.width = 4;
  good.height = 4;
  good.cells.assign(16, OccupancyGrid::kOccupied);
  RoseOptions options;
  options.peak_height = 2;
  try {
    declutter(good, options);
    FAIL() << "no exception";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("peak_height"), std::string::npos) << e.what();
  }
}

TEST(RoseOptions, DefaultsAreTheOrklaConfigurationAndValidate) {
  const RoseOptions o;
  EXPECT_FALSE(o.Validate().has_value());
  EXPECT_EQ(o.peak_height, 0.05);
  EXPECT_TRUE(o.smooth);
  EXPECT_EQ(o.smoothing_sigma_bins, 0.5);
  EXPECT_EQ(o.filter_level, 0.18);
  EXPECT_EQ(o.pair_angle_tolerance_rad, 0.1);
}

TEST(RoseOptions, EachBadFieldIsNamed) {
  const auto field_of = [](auto mutate) {
    RoseOptions o;
    mutate(o);
    const auto e = o.Validate();
    return e ? e->field : std::string("(valid)");
  };
  EXPECT_EQ(field_of([](RoseOptions& o) { o.occupied_min_percent = 0; }), "occupied_min_percent");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.orientation_bins = 7; }), "orientation_bins");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.orientation_bins = 721; }), "orientation_bins");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.peak_height = -0.1; }), "peak_height");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.peak_height = NAN; }), "peak_height");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.smoothing_sigma_bins = 0; }), "smoothing_sigma_bins");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.pair_angle_tolerance_rad = 2; }), "pair_angle_tolerance_rad");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.band_half_width_cells = 0; }), "band_half_width_cells");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.filter_level = 1.5; }), "filter_level");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.filter_level = INFINITY; }), "filter_level");
  EXPECT_EQ(field_of([](RoseOptions& o) { o.smooth = false; }), "(valid)");
}

}  // namespace
}  // namespace semmap::declutter
