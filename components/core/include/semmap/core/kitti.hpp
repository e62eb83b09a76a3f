#pragma once
// KITTI Velodyne scans: float32 records (x, y, z, reflectance), no header.

#include <string>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/resource_limits.hpp"

namespace semmap {

// Throws ParseError when the file size is not a multiple of 16 bytes or it cannot be read, is not
// a regular file, is over limits.max_file_bytes or holds more than limits.max_cloud_points points.
PointCloud read_kitti_bin(const std::string& path, const ResourceLimits& limits = default_resource_limits());
void write_kitti_bin(const std::string& path, const PointCloud& cloud);

}  // namespace semmap
