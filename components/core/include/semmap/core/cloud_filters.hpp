#pragma once
// Small point-cloud operations every pipeline stage needs: rigid transform, range crop and a voxel
// filter. Non-finite points are dropped by every filter here (never passed on silently).

#include <Eigen/Geometry>

#include "semmap/core/point_cloud.hpp"

namespace semmap {

// The cloud with every point mapped by T_new_old; frame_id becomes new_frame_id and sensor_origin
// is mapped too. Intensity, stamp and seq are kept.
PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& T_new_old, const std::string& new_frame_id);

// Points whose distance from cloud.sensor_origin lies in [min_range_m, max_range_m] and are finite.
PointCloud crop_range(const PointCloud& cloud, double min_range_m, double max_range_m);

// One point per occupied cubic voxel of edge leaf_m: the centroid of the finite points in it (and
// their mean intensity), like pcl::VoxelGrid. Voxels are emitted in order of first occurrence, so
// the result is deterministic. leaf_m <= 0 keeps every finite point. Throws std::invalid_argument
// for a non-finite leaf or one so small that voxel indices overflow 21 bits.
PointCloud voxel_filter(const PointCloud& cloud, double leaf_m);

// Appends `more` (same frame) to `cloud`; intensity is kept only when both have it.
void append(PointCloud& cloud, const PointCloud& more);

}  // namespace semmap
