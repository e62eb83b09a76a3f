#include <gtest/gtest.h>

#include <random>

#include "semmap/occupancy/ground_plane.hpp"

namespace semmap::occupancy {
namespace {

TEST(GroundPlane, FindsATiltedFloorAmongClutter) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-10, 10);
  std::normal_distribution<double> noise(0, 0.01);
  const Eigen::Vector3d normal = Eigen::Vector3d(0.02, -0.01, 1).normalized();  // ~1.3 deg of tilt
  const double offset = 1.2;  // the floor 1.2 m below the map origin
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 5000; ++i) {
    const double x = u(rng), y = u(rng);
    const double z = -(normal.x() * x + normal.y() * y + offset) / normal.z();
    points.emplace_back(x, y, z + noise(rng));
  }
  // Pallets and rack beams below the sensor: many points, but each on a smaller surface.
  for (int i = 0; i < 3000; ++i) points.emplace_back(u(rng) * 0.1 + 3, u(rng), -1.2 + 0.15 * (i % 3) + 0.1);
  const auto ground = estimate_ground_plane(points, GroundOptions{});
  ASSERT_TRUE(ground);
  EXPECT_LT(std::acos(ground->normal_up.dot(normal)), 0.2 * M_PI / 180);
  EXPECT_NEAR(ground->offset_m, offset, 0.01);
  EXPECT_NEAR(ground->floor_z_m(0, 0), -1.2, 0.01);
  EXPECT_GE(ground->inliers, 4500u);
}

TEST(GroundPlane, NoNearLevelPlaneMeansNone) {
  std::vector<Eigen::Vector3d> wall;
  for (int i = 0; i < 1000; ++i) wall.emplace_back(2.0, i * 0.01, (i % 50) * 0.02);
  EXPECT_FALSE(estimate_ground_plane(wall, GroundOptions{}));
  EXPECT_FALSE(estimate_ground_plane({}, GroundOptions{}));
}

TEST(GroundOptions, ValidateNamesTheField) {
  GroundOptions o;
  o.inlier_distance_m = 0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "inlier_distance_m");
}

}  // namespace
}  // namespace semmap::occupancy
