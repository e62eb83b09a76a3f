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

TEST(NdtHistogram, DistanceRejectsDescriptorsOfDifferentSizes) {
  EXPECT_THROW(histogram_distance(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::places
