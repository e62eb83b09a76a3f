#include <gtest/gtest.h>

#include <cmath>

#include "semmap/core/cloud_filters.hpp"

namespace semmap {
namespace {

TEST(VoxelFilter, CentroidPerVoxelInFirstOccurrenceOrderAndDropsNonFinite) {
  PointCloud cloud;
  cloud.points = {{0.1f, 0.1f, 0.1f}, {1.2f, 0.0f, 0.0f}, {0.3f, 0.3f, 0.3f}, {NAN, 0.f, 0.f}, {-0.1f, 0.f, 0.f}};
  cloud.intensity = {1.f, 5.f, 3.f, 9.f, 7.f};
  const PointCloud out = voxel_filter(cloud, 0.5);
  ASSERT_EQ(out.size(), 3u);  // [0,0.5)^3, [1,1.5)x.., [-0.5,0)x..
  EXPECT_TRUE(out.points[0].isApprox(Eigen::Vector3f(0.2f, 0.2f, 0.2f)));
  EXPECT_FLOAT_EQ(out.intensity[0], 2.f);
  EXPECT_TRUE(out.points[1].isApprox(Eigen::Vector3f(1.2f, 0.f, 0.f)));
  EXPECT_FLOAT_EQ(out.points[2].x(), -0.1f);  // negative side gets its own voxel (floor, not truncation)
  EXPECT_FLOAT_EQ(out.intensity[2], 7.f);
}

TEST(VoxelFilter, ZeroLeafKeepsEveryFinitePointAndTinyLeafIsRejected) {
  PointCloud cloud;
  cloud.points = {{0.f, 0.f, 0.f}, {INFINITY, 0.f, 0.f}, {0.f, 0.f, 0.f}};
  EXPECT_EQ(voxel_filter(cloud, 0.0).size(), 2u);
  cloud.points = {{0.f, 0.f, 0.f}, {1000.f, 0.f, 0.f}};
  EXPECT_THROW(voxel_filter(cloud, 1e-4), std::invalid_argument);
  EXPECT_THROW(voxel_filter(cloud, NAN), std::invalid_argument);
}

TEST(CloudFilters, TransformAndCropUseTheSensorOrigin) {
  PointCloud cloud;
  cloud.points = {{1.f, 0.f, 0.f}, {5.f, 0.f, 0.f}, {0.f, NAN, 0.f}};
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(10, 0, 0);
  T.linear() = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const PointCloud moved = transformed(cloud, T, "map");
  EXPECT_EQ(moved.frame_id, "map");
  EXPECT_TRUE(moved.points[0].isApprox(Eigen::Vector3f(10.f, 1.f, 0.f)));
  EXPECT_TRUE(moved.sensor_origin.isApprox(Eigen::Vector3d(10, 0, 0)));
  const PointCloud near = crop_range(moved, 0.5, 2.0);
  ASSERT_EQ(near.size(), 1u);
  EXPECT_TRUE(near.points[0].isApprox(Eigen::Vector3f(10.f, 1.f, 0.f)));
}

}  // namespace
}  // namespace semmap
