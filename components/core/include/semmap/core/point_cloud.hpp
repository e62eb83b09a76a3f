#pragma once
// The point cloud every semmap algorithm works on: float32 xyz in one frame, optional intensity.

#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace semmap {

struct PointCloud {
  std::string frame_id = "sensor";        // frame the points are expressed in
  std::int64_t stamp_ns = 0;              // acquisition time, ns
  std::uint64_t seq = 0;                  // sequence number of the source
  Eigen::Vector3d sensor_origin = Eigen::Vector3d::Zero();  // m, in frame_id
  std::vector<Eigen::Vector3f> points;    // m, in frame_id
  std::vector<float> intensity;           // empty, or one value per point

  std::size_t size() const { return points.size(); }
  bool empty() const { return points.empty(); }
  bool has_intensity() const { return !intensity.empty(); }
  // True when intensity is empty or has one value per point.
  bool is_consistent() const { return intensity.empty() || intensity.size() == points.size(); }
};

}  // namespace semmap
