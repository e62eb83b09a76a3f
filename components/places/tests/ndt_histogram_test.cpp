#include "semmap/places/ndt_histogram.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "scenes.hpp"

namespace semmap::places {
namespace {

using testing::aisle_scan;
using testing::hall_scan;
using testing::rotated;

TEST(NdtHistogram, DefaultsGiveOruBinCountsInThreeRangeBands) {
  const NdtHistogramOptions o;
  EXPECT_FALSE(o.Validate());
  EXPECT_EQ(o.planar_bins(), 40);
  EXPECT_EQ(o.bins_per_band(), 51);  // 1 linear + 40 planar + 10 spherical
  EXPECT_EQ(o.bands(), 3);
  EXPECT_EQ(o.size(), 153);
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
  o.min_points_per_cell = 3;
  EXPECT_EQ(o.Validate()->field, "min_points_per_cell");
  EXPECT_THROW(ndt_histogram(aisle_scan(), o), std::invalid_argument);
}

TEST(NdtHistogram, EmptyScanGivesAllZeroDescriptorOfTheRightSize) {
  const NdtHistogram h = ndt_histogram(PointCloud{});
  EXPECT_EQ(h.bins.size(), 153);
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
  const int cap_bin = 1 + 40 - 1;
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
  EXPECT_DOUBLE_EQ(n.bins.head(51).sum(), 1.0);
  EXPECT_DOUBLE_EQ(f.bins.tail(51).sum(), 1.0);  // beyond 10 m: band 2
}

TEST(NdtHistogram, WallNormalsAreBinnedFromTheDominantDirection) {
  // The aisle's walls face +-y: the dominant azimuth is pi/2 and the walls land in sector 0.
  const NdtHistogram h = ndt_histogram(aisle_scan());
  EXPECT_NEAR(h.dominant_azimuth_rad, M_PI / 2, M_PI / 180);  // the mode's 1 degree resolution
  double sector0 = 0.0, other_walls = 0.0;
  for (int band = 0; band < 3; ++band) {
    sector0 += h.bins(band * 51 + 1);
    for (int s = 1; s < 13; ++s) other_walls += h.bins(band * 51 + 1 + s);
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

TEST(NdtHistogram, DistanceRejectsDescriptorsOfDifferentSizes) {
  EXPECT_THROW(histogram_distance(Eigen::VectorXd::Zero(3), Eigen::VectorXd::Zero(4)), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::places
