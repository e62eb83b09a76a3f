#include "semmap/registration/floor_height.hpp"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "semmap/registration/d2d_registration.hpp"
#include "semmap/registration/ndt_grid.hpp"

namespace semmap {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kMountHeightM = 1.2;

// What a 16-ring lidar at (sensor_x, 0, 0) sees of a flat floor kMountHeightM below it, in a frame
// level with the floor: one ring per downward beam, 0.2 deg apart in azimuth, 1 cm range noise.
void add_floor_rings(PointCloud& cloud, double sensor_x_m, std::mt19937& rng) {
  std::normal_distribution<double> noise(0.0, 0.01);
  for (double elevation_deg = -15.0; elevation_deg < -2.0; elevation_deg += 2.0) {
    const double range_m = kMountHeightM / std::tan(-elevation_deg * kPi / 180.0);
    for (double azimuth_deg = 0.0; azimuth_deg < 360.0; azimuth_deg += 0.2) {
      const double a = azimuth_deg * kPi / 180.0, r = range_m + noise(rng);
      cloud.points.emplace_back(static_cast<float>(sensor_x_m + r * std::cos(a)), static_cast<float>(r * std::sin(a)),
                                static_cast<float>(-kMountHeightM + noise(rng)));
    }
  }
}

// Vertical poles across the floor, so that a pose is defined in every direction.
void add_poles(PointCloud& cloud, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const double poles[][2] = {{-8, 3}, {6, 7}, {1, -9}, {11, -3}, {-5, -6}};
  for (const auto& pole : poles)
    for (int i = 0; i < 300; ++i) {
      const double a = 2 * kPi * u(rng);
      cloud.points.emplace_back(static_cast<float>(pole[0] + 0.1 * std::cos(a)),
                                static_cast<float>(pole[1] + 0.1 * std::sin(a)),
                                static_cast<float>(-kMountHeightM + 4 * u(rng)));
    }
}

TEST(FloorHeight, IsFoundUnderTheSensorAmongWallsAndRings) {
  std::mt19937 rng(3);
  PointCloud scan;
  add_floor_rings(scan, 0.0, rng);
  add_poles(scan, rng);
  const std::optional<double> floor_z = estimate_floor_z(scan);
  ASSERT_TRUE(floor_z.has_value());
  EXPECT_NEAR(*floor_z, -kMountHeightM, 0.005);
}

TEST(FloorHeight, IsNotClaimedWithoutPointsBelowTheSensorOrWithoutADominantHeight) {
  std::mt19937 rng(4);
  PointCloud above;
  add_poles(above, rng);
  for (auto& p : above.points) p.z() = std::abs(p.z()) + 0.5f;
  EXPECT_EQ(estimate_floor_z(above), std::nullopt);

  PointCloud slope;  // heights spread evenly over 3 m: no bin holds a fifth of them
  for (int i = 0; i < 3000; ++i) slope.points.emplace_back(0.01f * i, 0.0f, -1.0f - 0.001f * static_cast<float>(i));
  EXPECT_EQ(estimate_floor_z(slope), std::nullopt);
}

TEST(FloorHeight, FloorCellsOfAGridSpreadHorizontallyAndKeepTheirHeight) {
  std::mt19937 rng(5);
  PointCloud scan;
  add_floor_rings(scan, 0.0, rng);
  add_poles(scan, rng);
  NdtGridOptions options;
  options.resolution_m = 0.5;
  const NdtGrid plain(scan, options);
  options.floor_z_m = -kMountHeightM;
  const NdtGrid floored(scan, options);
  ASSERT_EQ(plain.size(), floored.size());
  const double widened = std::pow(2.0 * 0.5, 2);
  int floor_cells = 0, other_cells = 0;
  for (std::size_t i = 0; i < plain.size(); ++i) {
    const NdtCell& a = plain.cells()[i];
    const NdtCell& b = floored.cells()[i];
    ASSERT_EQ(a.index, b.index);
    if (std::abs(a.mean.z() + kMountHeightM) < 0.05) {
      ++floor_cells;
      EXPECT_DOUBLE_EQ(b.covariance(0, 0), widened);
      EXPECT_DOUBLE_EQ(b.covariance(1, 1), widened);
      EXPECT_DOUBLE_EQ(b.covariance(0, 1), 0.0);
      EXPECT_DOUBLE_EQ(b.covariance(2, 2), a.covariance(2, 2));
    } else if (a.mean.z() > 0.0) {
      ++other_cells;
      EXPECT_EQ(a.covariance, b.covariance);
    }
  }
  EXPECT_GT(floor_cells, 100);
  EXPECT_GT(other_cells, 10);
}

// The reason for floor cells: the rings move with the sensor, so matched ring to ring they hold the
// pose where the earlier scan was taken. The scan below was taken 0.3 m further along x.
TEST(FloorHeight, FloorRingsNoLongerHoldAMovedScanAtTheEarlierPose) {
  std::mt19937 rng(6);
  PointCloud map, scan;
  add_floor_rings(map, 0.0, rng);
  add_poles(map, rng);
  add_floor_rings(scan, 0.0, rng);  // the scan's own frame: the rings sit under it again
  PointCloud poles;
  add_poles(poles, rng);
  for (auto& p : poles.points) p.x() -= 0.3f;  // the sensor moved +0.3 m: the poles seem to move back
  scan.points.insert(scan.points.end(), poles.points.begin(), poles.points.end());

  RegistrationOptions options;
  options.resolutions_m = {2.0, 0.5};
  const auto run = [&](bool floor_height_only) {
    std::vector<NdtGrid> source, target;
    for (double r : options.resolutions_m) {
      NdtGridOptions level = grid_options_for(options, r);
      target.emplace_back(map, level);
      if (floor_height_only) level.floor_z_m = estimate_floor_z(scan);
      source.emplace_back(scan, level);
    }
    return register_d2d(source, target, Eigen::Isometry3d::Identity(), options);
  };
  const RegistrationResult held = run(false);
  const RegistrationResult freed = run(true);
  EXPECT_LT(held.T_target_source.translation().x(), 0.15) << "without floor cells the rings hold the scan back";
  EXPECT_NEAR(freed.T_target_source.translation().x(), 0.3, 0.03);
  EXPECT_NEAR(freed.T_target_source.translation().z(), 0.0, 0.02);
}

}  // namespace
}  // namespace semmap
