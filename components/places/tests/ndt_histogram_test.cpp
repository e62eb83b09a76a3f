#include "semmap/places/ndt_histogram.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "scenes.hpp"

namespace semmap::places {
namespace {

using testing::aisle_scan;
using testing::hall_scan;
using testing::rotated;

TEST(NdtHistogram, DefaultsGiveThreeRangeBandsOf48Bins) {
  const NdtHistogramOptions o;
  EXPECT_FALSE(o.Validate());
  EXPECT_EQ(o.planar_bins(), 37);     // 3 rings x 12 sectors + the cap
  EXPECT_EQ(o.bins_per_band(), 48);  // 1 linear + 37 planar + 10 spherical
  EXPECT_EQ(o.bands(), 3);
  EXPECT_EQ(o.size(), 144);
}

TEST(NdtHistogram, ValidateNamesTheField) {
  NdtHistogramOptions o;
  o.cell_m = 0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "cell_m");
  o = {};
  o.range_limits_m = {10.0, 5.0};
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "range_limits_m");
  o = {};
  o.planar_azimuth_bins = 13;  // odd: perpendicular walls would fall on a sector edge
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "planar_azimuth_bins");
  o = {};
  o.min_points_per_cell = 3;
  EXPECT_EQ(o.Validate()->field, "min_points_per_cell");
  EXPECT_THROW(ndt_histogram(aisle_scan(), o), std::invalid_argument);
}

TEST(NdtHistogram, EmptyScanGivesAllZeroDescriptorOfTheRightSize) {
  const NdtHistogram h = ndt_histogram(PointCloud{});
  EXPECT_EQ(h.bins.size(), 144);
  EXPECT_EQ(h.cells, 0);
  EXPECT_EQ(h.bins.sum(), 0.0);
}

TEST(NdtHistogram, NonFinitePointsAreIgnored) {
  PointCloud scan = aisle_scan();
  const NdtHistogram clean = ndt_histogram(scan);
  scan.points.push_back(Eigen::Vector3f(std::numeric_limits<float>::quiet_NaN(), 0, 0));
  scan.points.push_back(Eigen::Vector3f(std::numeric_limits<float>::infinity(), 0, 0));
  const NdtHistogram noisy = ndt_histogram(scan);
  EXPECT_EQ(noisy.cells, clean.cells);
  EXPECT_DOUBLE_EQ(histogram_distance(noisy.bins, clean.bins), 0.0);
}

TEST(NdtHistogram, FloorCellsArePlanarInTheCapBinOfTheirBand) {
  PointCloud floor;
  // Inside the cells [-2, 2) x [-2, 2): a plane reaching x = 2 would leave a line of points in the next cell.
  testing::add_plane(floor, {-1.95, -1.95, -1.2}, {3.9, 0, 0}, {0, 3.9, 0});  // within 5 m: band 0
  const NdtHistogram h = ndt_histogram(floor);
  ASSERT_GT(h.cells, 0);
  EXPECT_EQ(h.planar, h.cells);
  const int cap_bin = 1 + 37 - 1;
  EXPECT_DOUBLE_EQ(h.bins(cap_bin), 1.0);
}

TEST(NdtHistogram, PoleCellsAreLinear) {
  PointCloud pole;
  for (int i = 0; i < 400; ++i) pole.points.emplace_back(3.0f + 0.001f * static_cast<float>(i % 3), 0.5f, -1.0f + 0.01f * static_cast<float>(i));
  const NdtHistogram h = ndt_histogram(pole);
  ASSERT_GT(h.cells, 0);
  EXPECT_EQ(h.linear, h.cells);
  EXPECT_DOUBLE_EQ(h.bins(0), 1.0);  // linear bin of band 0 (the pole is 3 m away)
}

// A box of grid points filling (part of) one cell [3, 4) x [0, 1) x [0, 1): 9 x 9 points over 0.8 m
// and `z_points` over `z_extent_m`.
PointCloud box(int z_points, double z_extent_m) {
  PointCloud c;
  for (int i = 0; i < 9; ++i) {
    for (int j = 0; j < 9; ++j) {
      for (int k = 0; k < z_points; ++k) {
        c.points.emplace_back(3.1f + 0.1f * static_cast<float>(i), 0.1f + 0.1f * static_cast<float>(j),
                              0.1f + static_cast<float>(z_extent_m * k / std::max(1, z_points - 1)));
      }
    }
  }
  return c;
}

TEST(NdtHistogram, SphericalCellsAreBinnedByHowCloseToPlanarTheyAre) {
  // A cube of points: l1 = l2 = l3, log(l2 / l1) = 0: the first spherical bin of band 0.
  const NdtHistogram cube = ndt_histogram(box(9, 0.8));
  ASSERT_EQ(cube.cells, 1);
  EXPECT_EQ(cube.spherical, 1);
  EXPECT_DOUBLE_EQ(cube.bins(1 + 37 + 0), 1.0);
  // Flattened: n evenly spaced points over L have variance L^2 (n + 1) / (12 (n - 1)); x and y:
  // 0.64 * 10 / 96, z (3 points over 0.25 m): 0.0625 * 4 / 24; l2 / l1 = 6.4, below the planar 50:
  // spherical, bin floor(log 6.4 / (log 50 / 10)) = 4.
  const NdtHistogram flat = ndt_histogram(box(3, 0.25));
  ASSERT_EQ(flat.cells, 1);
  EXPECT_EQ(flat.spherical, 1);
  EXPECT_DOUBLE_EQ(flat.bins(1 + 37 + 4), 1.0);
}

TEST(NdtHistogram, RangeBandsSeparateNearAndFarWalls) {
  PointCloud near_wall, far_wall;
  testing::add_plane(near_wall, {3, -1, -1}, {0, 2, 0}, {0, 0, 2});
  testing::add_plane(far_wall, {12, -1, -1}, {0, 2, 0}, {0, 0, 2});
  const NdtHistogram n = ndt_histogram(near_wall), f = ndt_histogram(far_wall);
  EXPECT_DOUBLE_EQ(n.bins.head(48).sum(), 1.0);
  EXPECT_DOUBLE_EQ(f.bins.tail(48).sum(), 1.0);  // beyond 10 m: band 2
}

TEST(NdtHistogram, WallNormalsAreBinnedFromTheDominantDirection) {
  // The aisle's walls face +-y: the dominant azimuth is pi/2 and the walls land in sector 0.
  const NdtHistogram h = ndt_histogram(aisle_scan());
  EXPECT_NEAR(h.dominant_azimuth_rad, M_PI / 2, M_PI / 180);  // the mode's 1 degree resolution
  double sector0 = 0.0, other_walls = 0.0;
  for (int band = 0; band < 3; ++band) {
    sector0 += h.bins(band * 48 + 1);
    for (int s = 1; s < 12; ++s) other_walls += h.bins(band * 48 + 1 + s);
  }
  EXPECT_GT(sector0, 0.3);
  EXPECT_LT(other_walls, 0.02);
}

TEST(NdtHistogram, RotationAboutTheVerticalBarelyChangesTheDescriptor) {
  const NdtHistogram aisle = ndt_histogram(aisle_scan());
  const NdtHistogram hall = ndt_histogram(hall_scan());
  const double between_places = histogram_distance(aisle.bins, hall.bins);
  for (double yaw_deg : {10.0, 37.0, 90.0, 145.0}) {
    const NdtHistogram turned = ndt_histogram(rotated(aisle_scan(), yaw_deg * M_PI / 180));
    // Rotated, the planes cut the axis-aligned cells differently, so the counts move a little;
    // a fifth of the distance between an aisle and a hall leaves room for that and no more.
    EXPECT_LT(histogram_distance(aisle.bins, turned.bins), 0.2 * between_places) << yaw_deg << " deg";
  }
}

TEST(NdtHistogram, PerpendicularWallsLandInTheMiddleSector) {
  // The aisle end's cross wall is perpendicular to the racks: sector 6 of 12 (centred on 90 degrees
  // from the dominant direction), whatever the heading.
  for (double yaw_deg : {0.0, 33.0, 90.0, 131.0}) {
    const NdtHistogram h = ndt_histogram(rotated(testing::aisle_end_scan(), yaw_deg * M_PI / 180));
    double sector6 = 0.0, sector5_7 = 0.0;
    for (int band = 0; band < 3; ++band) {
      sector6 += h.bins(band * 48 + 1 + 6);
      sector5_7 += h.bins(band * 48 + 1 + 5) + h.bins(band * 48 + 1 + 7);
    }
    EXPECT_GT(sector6, 0.05) << yaw_deg << " deg";  // 8 m x 4 m of wall: ~30 of ~250 cells
    EXPECT_LT(sector5_7, 0.2 * sector6) << yaw_deg << " deg";
  }
}

TEST(NdtHistogram, AisleEndTurnedThroughAllHeadingsStaysWithinHalfTheDefaultDelta) {
  // Two perpendicular wall directions, turned 0-180 degrees in 2 degree steps. Bound: half the
  // default delta (0.1). Every turned copy within delta/2 of the unturned one puts any two of them
  // within delta of each other (triangle inequality), so no split at the default delta can tell
  // headings of one place apart. Before the turned second grid and the even sector count this
  // scene reached 0.11 (mean 0.08; measured: mean 0.002, max 0.005 now).
  const double bound = 0.5 * 0.1;
  for (const PointCloud& scene : {testing::aisle_end_scan()}) {
    const NdtHistogram unturned = ndt_histogram(scene);
    double worst = 0.0;
    for (int yaw_deg = 0; yaw_deg <= 180; yaw_deg += 2) {
      const NdtHistogram turned = ndt_histogram(rotated(scene, yaw_deg * M_PI / 180));
      const double d = histogram_distance(unturned.bins, turned.bins);
      EXPECT_LT(d, bound) << yaw_deg << " deg";
      worst = std::max(worst, d);
    }
    EXPECT_GT(worst, 0.0);  // the turned scans are really different point sets
  }
}

TEST(NdtHistogram, NearTieOfPerpendicularWallsGoesToTheNearerOnesWhateverTheHeading) {
  // A corner: a wall 2.5 m to the side (normal along y) and one as large 6.5 m ahead (normal
  // along x). The counts are close, so the nearer wall's direction is dominant at every heading.
  PointCloud corner;
  testing::add_plane(corner, {-5.7, 2.5, -1.2}, {12.2, 0, 0}, {0, 0, 4});
  testing::add_plane(corner, {6.5, -5.7, -1.2}, {0, 12.2, 0}, {0, 0, 4});
  NdtHistogramOptions count_only;
  count_only.perpendicular_tie_ratio = 0.0;
  int far_wall_wins_by_count = 0;
  for (int yaw_deg = 0; yaw_deg < 180; yaw_deg += 10) {
    const double nearer_rad = M_PI / 2 + yaw_deg * M_PI / 180;
    const NdtHistogram h = ndt_histogram(rotated(corner, yaw_deg * M_PI / 180));
    EXPECT_LT(std::abs(std::remainder(h.dominant_azimuth_rad - nearer_rad, M_PI)), 2 * M_PI / 180)
        << yaw_deg << " deg";  // the refined direction: within 2 degrees
    const NdtHistogram by_count = ndt_histogram(rotated(corner, yaw_deg * M_PI / 180), count_only);
    if (std::abs(std::remainder(by_count.dominant_azimuth_rad - nearer_rad, M_PI)) > M_PI / 4) ++far_wall_wins_by_count;
  }
  EXPECT_GT(far_wall_wins_by_count, 0);  // without the rule the choice does depend on the heading
}

TEST(NdtHistogram, DistanceRejectsDescriptorsOfDifferentSizes) {
  EXPECT_THROW(histogram_distance(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::places
