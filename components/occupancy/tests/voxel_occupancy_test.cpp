#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <set>

#include "semmap/occupancy/voxel_occupancy.hpp"

namespace semmap::occupancy {
namespace {

constexpr std::size_t kGiB = std::size_t{1} << 30;

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

PointCloud cloud_of(std::initializer_list<Eigen::Vector3f> points, const Eigen::Vector3d& origin = Eigen::Vector3d::Zero()) {
  PointCloud c;
  c.points = points;
  c.sensor_origin = origin;
  return c;
}

// A 4 x 2 x 2 m grid at 0.1 m with its corner at the map origin, sensor at (0.05, 0.05, 0.05).
VoxelOccupancyMap small_map(const SensorModelOptions& model = {}) {
  return VoxelOccupancyMap({Eigen::Vector3d::Zero(), Eigen::Vector3d(4, 2, 2)}, 0.1, model, kGiB);
}

const Eigen::Isometry3d kAtCorner = Eigen::Isometry3d(Eigen::Translation3d(0.05, 0.05, 0.05));

TEST(VoxelOccupancyMap, AxisRayMissesEveryVoxelBeforeItsEndAndHitsTheEnd) {
  VoxelOccupancyMap map = small_map();
  EXPECT_EQ(map.size(), Eigen::Vector3i(40, 20, 20));
  const ScanInsertStats stats = map.insert_scan(cloud_of({{1.0f, 0.0f, 0.0f}}), kAtCorner);  // ends at x = 1.05
  EXPECT_EQ(stats.rays, 1u);
  EXPECT_EQ(stats.hits, 1u);
  EXPECT_EQ(stats.voxels_hit, 1u);
  EXPECT_EQ(stats.voxels_missed, 10u);
  for (int x = 0; x < 10; ++x) EXPECT_FLOAT_EQ(map.log_odds(map.index({x, 0, 0})), logit(0.4)) << x;
  EXPECT_FLOAT_EQ(map.log_odds(map.index({10, 0, 0})), logit(0.7));
  EXPECT_FALSE(map.observed(map.index({11, 0, 0})));
  EXPECT_FALSE(map.observed(map.index({0, 1, 0})));
  EXPECT_NEAR(map.probability(map.index({10, 0, 0})), 0.7, 1e-6);
}

TEST(VoxelOccupancyMap, UpdatesAVoxelOncePerScanAndAHitOutranksAMiss) {
  VoxelOccupancyMap map = small_map();
  // Two endpoints in voxel 10 and a longer ray through it: voxel 10 is hit once, never missed;
  // voxels 0..9 are passed by all three rays and missed once.
  const ScanInsertStats stats =
      map.insert_scan(cloud_of({{1.0f, 0.0f, 0.0f}, {1.02f, 0.01f, 0.0f}, {2.0f, 0.0f, 0.0f}}), kAtCorner);
  EXPECT_EQ(stats.hits, 3u);
  EXPECT_EQ(stats.voxels_hit, 2u);  // voxels 10 and 20
  EXPECT_FLOAT_EQ(map.log_odds(map.index({10, 0, 0})), logit(0.7));
  EXPECT_FLOAT_EQ(map.log_odds(map.index({5, 0, 0})), logit(0.4));
  EXPECT_FLOAT_EQ(map.log_odds(map.index({15, 0, 0})), logit(0.4));
  EXPECT_FLOAT_EQ(map.log_odds(map.index({20, 0, 0})), logit(0.7));
}

TEST(VoxelOccupancyMap, ClampsSoThatWhatLeftIsClearedByLaterRays) {
  VoxelOccupancyMap map = small_map();
  for (int scan = 0; scan < 20; ++scan) map.insert_scan(cloud_of({{1.0f, 0.0f, 0.0f}}), kAtCorner);
  const std::size_t person = map.index({10, 0, 0});
  EXPECT_FLOAT_EQ(map.log_odds(person), logit(0.971));  // clamped, not 20 hits' worth
  EXPECT_FLOAT_EQ(map.log_odds(map.index({3, 0, 0})), logit(0.1192));
  // The person walks away: rays to the wall behind pass through. From the clamp (3.51) each miss
  // takes 0.405 off: 9 scans bring it below 0.5.
  int scans = 0;
  while (map.probability(person) >= 0.5) {
    map.insert_scan(cloud_of({{3.0f, 0.0f, 0.0f}}), kAtCorner);
    ++scans;
  }
  EXPECT_EQ(scans, 9);
}

TEST(VoxelOccupancyMap, CutsRaysAtMaxRangeAndAtTheGridsEdgeWithoutAHit) {
  SensorModelOptions model;
  model.max_range_m = 1.0;
  VoxelOccupancyMap map = small_map(model);
  ScanInsertStats stats = map.insert_scan(cloud_of({{3.0f, 0.0f, 0.0f}}), kAtCorner);
  EXPECT_EQ(stats.hits, 0u);
  EXPECT_EQ(stats.cut_rays, 1u);
  EXPECT_EQ(stats.voxels_missed, 11u);  // 0.05 .. 1.05 m: voxels 0..10
  EXPECT_FALSE(map.observed(map.index({11, 0, 0})));
  VoxelOccupancyMap map2 = small_map();
  stats = map2.insert_scan(cloud_of({{10.0f, 0.0f, 0.0f}, {0.0f, 0.0f, -5.0f}}), kAtCorner);
  EXPECT_EQ(stats.hits, 0u);
  EXPECT_EQ(stats.cut_rays, 2u);
  EXPECT_EQ(stats.voxels_missed, 40u + 0u);  // the x ray to the edge; the -z ray stays in voxel 0
  EXPECT_FLOAT_EQ(map2.log_odds(map2.index({39, 0, 0})), logit(0.4));
}

// Random rays: the voxels marked are exactly a face-connected chain from the sensor's voxel to the
// end voxel (|dx| + |dy| + |dz| + 1 voxels), and every voxel a fine sampling of the segment
// passes through is among them.
TEST(VoxelOccupancyMap, TracesEveryVoxelTheSegmentCrosses) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.01, 0.99);
  for (int trial = 0; trial < 200; ++trial) {
    VoxelOccupancyMap map({Eigen::Vector3d::Zero(), Eigen::Vector3d(3, 3, 3)}, 0.1, {}, kGiB);
    const Eigen::Vector3d o(u(rng) * 3, u(rng) * 3, u(rng) * 3), e(u(rng) * 3, u(rng) * 3, u(rng) * 3);
    const Eigen::Isometry3d T{Eigen::Translation3d(o)};
    map.insert_scan(cloud_of({(e - o).cast<float>()}), T);
    std::set<std::size_t> marked;
    for (std::size_t i = 0; i < map.voxel_count(); ++i) {
      if (map.observed(i)) marked.insert(i);
    }
    const Eigen::Vector3i vo = *map.voxel_at(o), ve = *map.voxel_at(e);
    EXPECT_EQ(marked.size(), static_cast<std::size_t>((ve - vo).cwiseAbs().sum() + 1)) << trial;
    for (int s = 0; s <= 20000; ++s) {
      const Eigen::Vector3d p = o + (e - o) * (s / 20000.0);
      EXPECT_TRUE(marked.count(map.index(*map.voxel_at(p)))) << "trial " << trial << " sample " << s;
      if (::testing::Test::HasFailure()) return;
    }
    EXPECT_GT(map.log_odds(map.index(ve)), 0.0f);
  }
}

TEST(VoxelOccupancyMap, SkipsAndCountsPointsThatAreNotFinite) {
  VoxelOccupancyMap map = small_map();
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const ScanInsertStats stats = map.insert_scan(cloud_of({{nan, 0, 0}, {1, inf, 0}, {1, 0, 0}}), kAtCorner);
  EXPECT_EQ(stats.invalid_points, 2u);
  EXPECT_EQ(stats.rays, 1u);
  EXPECT_EQ(stats.hits, 1u);
}

TEST(VoxelOccupancyMap, RefusesASensorOriginOutsideTheGrid) {
  VoxelOccupancyMap map = small_map();
  try {
    map.insert_scan(cloud_of({{1, 0, 0}}), Eigen::Isometry3d(Eigen::Translation3d(5.0, 1.0, 1.0)));
    FAIL() << "expected std::invalid_argument";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("sensor origin (5, 1, 1) m lies outside the map bounds [0, 4] x [0, 2] x [0, 2] m"),
              std::string::npos)
        << e.what();
  }
}

TEST(VoxelOccupancyMap, RefusesAMapTooLargeForMemoryWithTheSizeItWouldNeed) {
  const Bounds3 bounds{Eigen::Vector3d(-500, -500, -1), Eigen::Vector3d(500, 500, 9)};
  // 20,000 x 20,000 x 200 voxels at 5 cm, 8 bytes each.
  EXPECT_EQ(VoxelOccupancyMap::bytes_needed(bounds, 0.05), std::size_t{80000000000} * 8);
  try {
    VoxelOccupancyMap map(bounds, 0.05, {}, 4 * kGiB);
    FAIL() << "expected MapTooLarge";
  } catch (const MapTooLarge& e) {
    EXPECT_EQ(e.bytes_needed(), std::size_t{640000000000});
    EXPECT_NE(std::string(e.what()).find("20000 x 20000 x 200 voxels at 0.05 m would need 596 GiB, more than the 4 GiB"),
              std::string::npos)
        << e.what();
  }
}

TEST(VoxelOccupancyMap, AlignsGridCornersToMultiplesOfTheResolution) {
  VoxelOccupancyMap map({Eigen::Vector3d(-1.234, 0.27, -0.5), Eigen::Vector3d(2.01, 1.0, 0.5)}, 0.1, {}, kGiB);
  EXPECT_NEAR(map.origin_m().x(), -1.3, 1e-12);
  EXPECT_NEAR(map.origin_m().y(), 0.2, 1e-12);
  EXPECT_EQ(map.size(), Eigen::Vector3i(34, 8, 10));
}

TEST(SensorModelOptions, ValidateNamesTheField) {
  SensorModelOptions model;
  model.p_hit = 0.4;
  ASSERT_TRUE(model.Validate());
  EXPECT_EQ(model.Validate()->field, "p_hit");
  model = {};
  model.max_range_m = 0;
  EXPECT_EQ(model.Validate()->field, "max_range_m");
}

}  // namespace
}  // namespace semmap::occupancy
