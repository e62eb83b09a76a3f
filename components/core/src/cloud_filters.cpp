#include "semmap/core/cloud_filters.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "semmap/core/flat_index_map.hpp"

namespace semmap {

PointCloud transformed(const PointCloud& cloud, const Eigen::Isometry3d& T_new_old, const std::string& new_frame_id) {
  PointCloud out;
  out.frame_id = new_frame_id;
  out.stamp_ns = cloud.stamp_ns;
  out.seq = cloud.seq;
  out.sensor_origin = T_new_old * cloud.sensor_origin;
  out.intensity = cloud.intensity;
  out.points.reserve(cloud.size());
  const Eigen::Isometry3f T = T_new_old.cast<float>();
  for (const auto& p : cloud.points) out.points.push_back(T * p);
  return out;
}

PointCloud crop_range(const PointCloud& cloud, double min_range_m, double max_range_m) {
  PointCloud out;
  out.frame_id = cloud.frame_id;
  out.stamp_ns = cloud.stamp_ns;
  out.seq = cloud.seq;
  out.sensor_origin = cloud.sensor_origin;
  const Eigen::Vector3f origin = cloud.sensor_origin.cast<float>();
  const double min2 = min_range_m * min_range_m, max2 = max_range_m * max_range_m;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) continue;
    const double r2 = (p - origin).squaredNorm();
    if (r2 < min2 || r2 > max2) continue;
    out.points.push_back(p);
    if (cloud.has_intensity()) out.intensity.push_back(cloud.intensity[i]);
  }
  return out;
}

PointCloud voxel_filter(const PointCloud& cloud, double leaf_m) {
  if (!std::isfinite(leaf_m)) throw std::invalid_argument("voxel_filter: leaf must be finite");
  PointCloud out;
  out.frame_id = cloud.frame_id;
  out.stamp_ns = cloud.stamp_ns;
  out.seq = cloud.seq;
  out.sensor_origin = cloud.sensor_origin;
  const bool with_intensity = cloud.has_intensity() && cloud.is_consistent();
  if (leaf_m <= 0) {
    for (std::size_t i = 0; i < cloud.size(); ++i) {
      if (!cloud.points[i].allFinite()) continue;
      out.points.push_back(cloud.points[i]);
      if (with_intensity) out.intensity.push_back(cloud.intensity[i]);
    }
    return out;
  }
  struct Sum {
    Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
    double intensity = 0.0;
    std::uint32_t count = 0;
  };
  constexpr std::int64_t kHalfRange = 1 << 20;  // 21 bits per axis, signed
  FlatIndexMap slot_of(cloud.size() / 2);
  std::vector<Sum> sums;
  for (std::size_t i = 0; i < cloud.size(); ++i) {
    const Eigen::Vector3f& p = cloud.points[i];
    if (!p.allFinite()) continue;
    std::uint64_t key = 0;
    for (int axis = 0; axis < 3; ++axis) {
      const std::int64_t index = static_cast<std::int64_t>(std::floor(p[axis] / leaf_m));
      if (index < -kHalfRange || index >= kHalfRange) {
        throw std::invalid_argument("voxel_filter: leaf " + std::to_string(leaf_m) +
                                    " m too small for the cloud's extent (voxel index overflows 21 bits)");
      }
      key |= static_cast<std::uint64_t>(index + kHalfRange) << (21 * axis);
    }
    const auto [slot, inserted] = slot_of.try_emplace(key, static_cast<std::uint32_t>(sums.size()));
    if (inserted) sums.emplace_back();
    Sum& sum = sums[slot];
    sum.xyz += p.cast<double>();
    if (with_intensity) sum.intensity += cloud.intensity[i];
    ++sum.count;
  }
  out.points.reserve(sums.size());
  for (const Sum& sum : sums) {
    out.points.push_back((sum.xyz / sum.count).cast<float>());
    if (with_intensity) out.intensity.push_back(static_cast<float>(sum.intensity / sum.count));
  }
  return out;
}

void append(PointCloud& cloud, const PointCloud& more) {
  const bool keep_intensity = (cloud.empty() || cloud.has_intensity()) && more.has_intensity();
  if (!keep_intensity) cloud.intensity.clear();
  cloud.points.insert(cloud.points.end(), more.points.begin(), more.points.end());
  if (keep_intensity) cloud.intensity.insert(cloud.intensity.end(), more.intensity.begin(), more.intensity.end());
}

}  // namespace semmap
