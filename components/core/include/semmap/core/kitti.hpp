#pragma once
// KITTI Velodyne scans: float32 records (x, y, z, reflectance), no header.

#include <string>

#include "semmap/core/point_cloud.hpp"

namespace semmap {

// Throws ParseError when the file size is not a multiple of 16 bytes or it cannot be read.
PointCloud read_kitti_bin(const std::string& path);
void write_kitti_bin(const std::string& path, const PointCloud& cloud);

}  // namespace semmap
