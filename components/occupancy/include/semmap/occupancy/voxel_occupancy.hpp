#pragma once
// A dense 3D voxel occupancy map in the map frame, updated by raytracing scans from their sensor
// origin: log-odds per voxel with the inverse sensor model of OctoMap (Hornung et al., AR 2013),
// the model the benchmark's peer uses, and the per-scan rule NDT-OM shares with it (Saarinen et
// al., IJRR 2013): within one scan a voxel is updated at most once, and a hit outranks a miss, so
// the many rays near the sensor do not count a voxel free many times over.
//
// Frames and units: the grid is axis-aligned in the map frame, voxel (0, 0, 0)'s outer corner at
// origin_m; voxel (x, y, z) spans origin_m + [x, x + 1) * resolution_m (likewise y, z).

#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"

namespace semmap::occupancy {

// The inverse sensor model; OctoMap's defaults.
struct SensorModelOptions {
  double p_hit = 0.7;           // probability that a voxel holding an endpoint is occupied
  double p_miss = 0.4;          // ... that a voxel a ray passed through is occupied
  double p_clamp_min = 0.1192;  // clamping keeps the map able to change (people leave)
  double p_clamp_max = 0.971;
  double max_range_m = 30.0;    // a longer ray is cut there: free up to the cut, no hit

  std::optional<OptionError> Validate() const;
};

// An axis-aligned box in the map frame, m.
struct Bounds3 {
  Eigen::Vector3d min_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d max_m = Eigen::Vector3d::Zero();
};

// Thrown when a requested grid would need more memory than allowed; says how much it needs.
class MapTooLarge : public std::length_error {
 public:
  MapTooLarge(const std::string& what, std::size_t bytes_needed)
      : std::length_error(what), bytes_needed_(bytes_needed) {}
  std::size_t bytes_needed() const { return bytes_needed_; }

 private:
  std::size_t bytes_needed_;
};

// What one scan did to the map (outcomes as data).
struct ScanInsertStats {
  std::size_t rays = 0;            // finite points traced
  std::size_t invalid_points = 0;  // NaN or infinite coordinates, skipped
  std::size_t hits = 0;            // endpoints inside the grid and within max range
  std::size_t cut_rays = 0;        // cut at max range or where they leave the grid: no hit
  std::size_t voxels_hit = 0;      // distinct voxels updated as occupied
  std::size_t voxels_missed = 0;   // distinct voxels updated as free
};

class VoxelOccupancyMap {
 public:
  static constexpr std::size_t kBytesPerVoxel = 8;  // log-odds and scan stamp, side by side

  // The grid covers `bounds` (widened to whole voxels, corners on multiples of resolution_m so
  // that grids of the same resolution line up). Throws std::invalid_argument for a bad model,
  // resolution or bounds, and MapTooLarge when it would need more than max_bytes.
  VoxelOccupancyMap(const Bounds3& bounds, double resolution_m, const SensorModelOptions& model,
                    std::size_t max_bytes);

  // Bytes a grid over `bounds` at `resolution_m` needs (what the constructor checks).
  static std::size_t bytes_needed(const Bounds3& bounds, double resolution_m);

  // Raytraces every point of the sensor-frame cloud from cloud.sensor_origin, placed by
  // T_map_sensor. Throws std::invalid_argument when the sensor origin lies outside the grid (its
  // rays could not be traced from where they start) or is not finite.
  ScanInsertStats insert_scan(const PointCloud& cloud_sensor, const Eigen::Isometry3d& T_map_sensor);

  void clear();

  double resolution_m() const { return resolution_m_; }
  const Eigen::Vector3d& origin_m() const { return origin_m_; }
  const Eigen::Vector3i& size() const { return size_; }
  std::size_t voxel_count() const { return voxel_count_; }
  std::size_t bytes() const { return voxel_count() * kBytesPerVoxel; }
  const SensorModelOptions& model() const { return model_; }

  bool contains(const Eigen::Vector3i& v) const {
    return v.x() >= 0 && v.y() >= 0 && v.z() >= 0 && v.x() < size_.x() && v.y() < size_.y() && v.z() < size_.z();
  }
  std::size_t index(const Eigen::Vector3i& v) const {
    return (static_cast<std::size_t>(v.z()) * static_cast<std::size_t>(size_.y()) + static_cast<std::size_t>(v.y())) *
               static_cast<std::size_t>(size_.x()) +
           static_cast<std::size_t>(v.x());
  }
  // The voxel holding a map-frame point, or nullopt outside the grid.
  std::optional<Eigen::Vector3i> voxel_at(const Eigen::Vector3d& p_map_m) const;
  Eigen::Vector3d voxel_centre_m(const Eigen::Vector3i& v) const {
    return origin_m_ + (v.cast<double>() + Eigen::Vector3d::Constant(0.5)) * resolution_m_;
  }

  bool observed(std::size_t i) const { return voxels_[i].scan != 0; }
  float log_odds(std::size_t i) const { return voxels_[i].log_odds; }
  double probability(std::size_t i) const;

 private:
  void trace_misses(const Eigen::Vector3d& from, const Eigen::Vector3d& to, bool skip_last, ScanInsertStats& stats);

  double resolution_m_;
  Eigen::Vector3d origin_m_;
  Eigen::Vector3i size_;
  SensorModelOptions model_;
  float l_hit_, l_miss_, l_min_, l_max_;
  // One struct per voxel so that a ray's visit touches one cache line, not two.
  struct Voxel {
    float log_odds;
    std::uint32_t scan;  // the last scan that updated it; 0: never observed
  };
  static_assert(sizeof(Voxel) == kBytesPerVoxel);
  struct FreeDeleter {
    void operator()(Voxel* p) const;
  };
  // calloc'd: the OS hands out zero pages as they are first touched, so the parts of a large grid
  // that no ray reaches (behind walls, inside racks) cost neither time nor memory.
  std::unique_ptr<Voxel[], FreeDeleter> voxels_;
  std::size_t voxel_count_ = 0;
  std::uint32_t scan_ = 0;
  struct RayEnd {
    Eigen::Vector3d end;  // grid units
    bool hit;
  };
  std::vector<RayEnd> ray_ends_;  // per scan; a member so its memory is reused
};

}  // namespace semmap::occupancy
