#include "semmap/places/openness.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "scenes.hpp"
#include "semmap/places/place_descriptor.hpp"

namespace semmap::places {
namespace {

using testing::aisle_scan;
using testing::hall_scan;
using testing::rotated;

// Share of sectors whose free range is below `range_m` (range_m must be one of the bin edges).
double share_below(const Eigen::VectorXd& shares, const OpennessOptions& o, double range_m) {
  double sum = 0.0;
  for (std::size_t i = 0; i < o.range_edges_m.size() && o.range_edges_m[i] <= range_m; ++i) sum += shares(static_cast<Eigen::Index>(i));
  return sum;
}

TEST(Openness, ValidateNamesTheField) {
  OpennessOptions o;
  EXPECT_FALSE(o.Validate());
  EXPECT_EQ(o.size(), 9);
  o.azimuth_sectors = 3;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "azimuth_sectors");
  o = {};
  o.range_edges_m = {2.0, 1.0};
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "range_edges_m");
  o = {};
  o.range_edges_m = {0.2};  // below min_range_m: the bin could never hold a sector
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "range_edges_m");
  o = {};
  o.band_above_m = 0.0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "band_above_m");
  o = {};
  o.min_range_m = std::numeric_limits<double>::quiet_NaN();
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "min_range_m");
  o.azimuth_sectors = 2;
  EXPECT_THROW(openness_histogram(aisle_scan(), o), std::invalid_argument);
}

TEST(Openness, AnEmptyScanIsOpenInEveryDirection) {
  const OpennessOptions o;
  const Eigen::VectorXd shares = openness_histogram(PointCloud{});
  ASSERT_EQ(shares.size(), o.size());
  EXPECT_DOUBLE_EQ(shares(o.size() - 1), 1.0);
  EXPECT_DOUBLE_EQ(shares.sum(), 1.0);
}

TEST(Openness, InAnAisleTwoThirdsOfTheDirectionsEndAtTheRacks) {
  // Faces 1.5 m either side: the free range at azimuth a from the aisle is 1.5 / |sin a|, below 3 m
  // where |sin a| > 1/2, i.e. for 2/3 of the directions; the four edges of that range may each
  // fall one 5 degree sector either way.
  const OpennessOptions o;
  const Eigen::VectorXd shares = openness_histogram(aisle_scan());
  EXPECT_NEAR(shares.sum(), 1.0, 1e-12);
  EXPECT_NEAR(share_below(shares, o, 3.0), 2.0 / 3.0, 4.0 / o.azimuth_sectors);
  EXPECT_DOUBLE_EQ(share_below(shares, o, 1.0), 0.0);  // no face nearer than 1.5 m (the floor is out of the band)
}

TEST(Openness, InAnOpenHallNoDirectionEndsNear) {
  const OpennessOptions o;
  const Eigen::VectorXd shares = openness_histogram(hall_scan());
  EXPECT_DOUBLE_EQ(share_below(shares, o, 10.0), 0.0);  // the floor is below the band; the wall 14 m away
  EXPECT_GT(shares(o.size() - 2), 0.0);                 // the wall, 14-15 m ahead
}

TEST(Openness, DoesNotDependOnTheHeading) {
  const OpennessOptions o;
  const Eigen::VectorXd unturned = openness_histogram(aisle_scan());
  // Turned by whole sectors, every sector's free range moves to another sector unchanged: the same
  // shares, up to the few sectors whose nearest return lies on a sector edge, which float rounding
  // moves across it (each moves 2/72 of L1; at most four here).
  for (int k = 0; k < o.azimuth_sectors; k += 5) {
    const double yaw_rad = k * 2 * M_PI / o.azimuth_sectors;
    const Eigen::VectorXd turned = openness_histogram(rotated(aisle_scan(), yaw_rad));
    EXPECT_LE((turned - unturned).lpNorm<1>(), 8.0 / o.azimuth_sectors + 1e-12) << k;
  }
  for (double yaw_deg = 0; yaw_deg < 360; yaw_deg += 7) {
    const Eigen::VectorXd turned = openness_histogram(rotated(aisle_scan(), yaw_deg * M_PI / 180));
    // A bin's sectors form four arcs (the aisle is symmetric); turning moves each arc end by at most
    // one sector, so a bin's share moves by at most 8 sectors' worth.
    EXPECT_LE((turned - unturned).lpNorm<Eigen::Infinity>(), 8.0 / o.azimuth_sectors) << yaw_deg;
  }
}

TEST(Openness, IgnoresTheRobotItselfAndInvalidPoints) {
  PointCloud scan = aisle_scan();
  const Eigen::VectorXd clean = openness_histogram(scan);
  scan.points.emplace_back(0.1f, 0.1f, 0.0f);  // a return off the robot's own body
  scan.points.emplace_back(std::numeric_limits<float>::quiet_NaN(), 0.0f, 0.0f);
  scan.points.emplace_back(0.0f, std::numeric_limits<float>::infinity(), 0.0f);
  EXPECT_EQ(openness_histogram(scan), clean);
}

TEST(PlaceDescriptor, TheSeedsDescriptorIsTheNdtHistogramAlone) {
  PlaceDescriptorOptions o;
  o.kind = PlaceDescriptorKind::kNdtHistogram;
  const PlaceDescriptor d = place_descriptor(aisle_scan(), o);
  EXPECT_EQ(d.values, ndt_histogram(aisle_scan()).bins);
  EXPECT_EQ(o.size(), 144);
}

TEST(PlaceDescriptor, OpennessFollowsTheHistogramWeightedByW) {
  PlaceDescriptorOptions o;
  o.openness_weight = 0.25;
  const PlaceDescriptor d = place_descriptor(aisle_scan(), o);
  ASSERT_EQ(d.values.size(), o.size());
  EXPECT_TRUE(d.values.head(144).isApprox(0.75 * ndt_histogram(aisle_scan()).bins));
  EXPECT_TRUE(d.values.tail(9).isApprox(0.25 * openness_histogram(aisle_scan())));
  EXPECT_NEAR(d.values.sum(), 1.0, 1e-12);
}

TEST(PlaceDescriptor, KindsAreNamedAndWeightsChecked) {
  for (PlaceDescriptorKind k : {PlaceDescriptorKind::kNdtHistogram, PlaceDescriptorKind::kNdtHistogramOpenness}) {
    EXPECT_EQ(parse_descriptor_kind(descriptor_kind_name(k)), k);
  }
  EXPECT_FALSE(parse_descriptor_kind("openness"));
  PlaceDescriptorOptions o;
  for (double w : {0.0, 1.0, std::nan("")}) {
    o.openness_weight = w;
    ASSERT_TRUE(o.Validate()) << w;
    EXPECT_EQ(o.Validate()->field, "openness_weight");
  }
  o.kind = PlaceDescriptorKind::kNdtHistogram;  // the weight does not matter without openness
  EXPECT_FALSE(o.Validate());
  o.ndt.cell_m = -1;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "cell_m");
}

}  // namespace
}  // namespace semmap::places
