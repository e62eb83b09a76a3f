#include "semmap/core/kitti.hpp"

#include <cstring>
#include <fstream>
#include <vector>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"

namespace semmap {

PointCloud read_kitti_bin(const std::string& path, const ResourceLimits& limits) {
  constexpr std::size_t kRecord = 4 * sizeof(float);
  // The point count is known from the size: checked before the bytes are read.
  check_claimed_count(path, 0, "points (16-byte records)", checked_file_size(path, limits) / kRecord,
                      limits.max_cloud_points, 0, 0);
  const std::string bytes = read_bounded_file(path, limits);
  if (bytes.size() % kRecord != 0) {
    throw ParseError(path, 0, "size " + std::to_string(bytes.size()) +
                                  " bytes is not a multiple of 16 (x, y, z, reflectance as float32)");
  }
  const std::size_t n = bytes.size() / kRecord;
  PointCloud cloud;
  cloud.points.resize(n);
  cloud.intensity.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    float record[4];
    std::memcpy(record, bytes.data() + i * kRecord, kRecord);
    cloud.points[i] = Eigen::Vector3f(record[0], record[1], record[2]);
    cloud.intensity[i] = record[3];
  }
  return cloud;
}

void write_kitti_bin(const std::string& path, const PointCloud& cloud) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error(path + ": cannot open for writing");
  std::vector<float> records(cloud.size() * 4);
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    records[4 * i + 0] = cloud.points[i].x();
    records[4 * i + 1] = cloud.points[i].y();
    records[4 * i + 2] = cloud.points[i].z();
    records[4 * i + 3] = cloud.has_intensity() ? cloud.intensity[i] : 0.0f;
  }
  out.write(reinterpret_cast<const char*>(records.data()), static_cast<std::streamsize>(records.size() * sizeof(float)));
  if (!out) throw std::runtime_error(path + ": write failed");
}

}  // namespace semmap
