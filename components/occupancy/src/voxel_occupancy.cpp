#include "semmap/occupancy/voxel_occupancy.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>

#include "semmap/core/format.hpp"

namespace semmap::occupancy {
namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

// First and one-past-last voxel index of [min, max) along one axis, on multiples of resolution.
// A bound within 1e-9 voxel of a voxel boundary is taken as on it (0.5 / 0.1 is not exactly 5).
std::pair<double, double> voxel_span(double min_m, double max_m, double resolution_m) {
  const double first = std::floor(min_m / resolution_m + 1e-9);
  const double last = std::max(first + 1.0, std::ceil(max_m / resolution_m - 1e-9));
  return {first, last};
}

}  // namespace

void VoxelOccupancyMap::FreeDeleter::operator()(Voxel* p) const { std::free(p); }

std::optional<OptionError> SensorModelOptions::Validate() const {
  if (!(p_hit > 0.5 && p_hit < 1.0)) return OptionError{"p_hit", "must be in (0.5, 1) (got " + format_number(p_hit) + ")"};
  if (!(p_miss > 0.0 && p_miss < 0.5)) return OptionError{"p_miss", "must be in (0, 0.5) (got " + format_number(p_miss) + ")"};
  if (!(p_clamp_min > 0.0 && p_clamp_min <= p_miss)) {
    return OptionError{"p_clamp_min", "must be in (0, p_miss] (got " + format_number(p_clamp_min) + ")"};
  }
  if (!(p_clamp_max >= p_hit && p_clamp_max < 1.0)) {
    return OptionError{"p_clamp_max", "must be in [p_hit, 1) (got " + format_number(p_clamp_max) + ")"};
  }
  if (!(std::isfinite(max_range_m) && max_range_m > 0)) return require_positive("max_range_m", max_range_m);
  return std::nullopt;
}

std::size_t VoxelOccupancyMap::bytes_needed(const Bounds3& bounds, double resolution_m) {
  double voxels = 1.0;
  for (int a = 0; a < 3; ++a) {
    const auto [first, last] = voxel_span(bounds.min_m[a], bounds.max_m[a], resolution_m);
    voxels *= last - first;
  }
  const double bytes = voxels * static_cast<double>(kBytesPerVoxel);
  return bytes >= static_cast<double>(std::numeric_limits<std::size_t>::max()) ? std::numeric_limits<std::size_t>::max()
                                                                               : static_cast<std::size_t>(bytes);
}

VoxelOccupancyMap::VoxelOccupancyMap(const Bounds3& bounds, double resolution_m, const SensorModelOptions& model,
                                     std::size_t max_bytes)
    : resolution_m_(resolution_m), model_(model) {
  if (auto e = model.Validate()) throw std::invalid_argument("occupancy: " + e->field + ": " + e->rule);
  if (!(std::isfinite(resolution_m) && resolution_m > 0)) {
    throw std::invalid_argument("occupancy: resolution_m must be finite and > 0 (got " + format_number(resolution_m) + ")");
  }
  if (!bounds.min_m.allFinite() || !bounds.max_m.allFinite() || (bounds.max_m.array() < bounds.min_m.array()).any()) {
    throw std::invalid_argument("occupancy: map bounds must be finite with min <= max");
  }
  const std::size_t needed = bytes_needed(bounds, resolution_m);
  for (int a = 0; a < 3; ++a) {
    const auto [first, last] = voxel_span(bounds.min_m[a], bounds.max_m[a], resolution_m);
    if (last - first > static_cast<double>(std::numeric_limits<int>::max() / 2)) {
      throw MapTooLarge("occupancy: the map is " + format_number((bounds.max_m[a] - bounds.min_m[a])) +
                            " m long along one axis, too many voxels at " + format_number(resolution_m) + " m",
                        needed);
    }
    origin_m_[a] = first * resolution_m;
    size_[a] = static_cast<int>(last - first);
  }
  if (needed > max_bytes) {
    throw MapTooLarge("occupancy: a map of " + std::to_string(size_.x()) + " x " + std::to_string(size_.y()) + " x " +
                          std::to_string(size_.z()) + " voxels at " + format_number(resolution_m) + " m would need " +
                          format_bytes(needed) + ", more than the " + format_bytes(max_bytes) +
                          " allowed (max_memory_mb); use a coarser resolution or a smaller area",
                      needed);
  }
  l_hit_ = logit(model.p_hit);
  l_miss_ = logit(model.p_miss);
  l_min_ = logit(model.p_clamp_min);
  l_max_ = logit(model.p_clamp_max);
  voxel_count_ = static_cast<std::size_t>(size_.x()) * size_.y() * size_.z();
  voxels_.reset(static_cast<Voxel*>(std::calloc(voxel_count_, sizeof(Voxel))));  // all-zero bytes: 0.0f, never observed
  if (!voxels_) throw MapTooLarge("occupancy: could not allocate " + format_bytes(needed) + " for the voxel map", needed);
}

void VoxelOccupancyMap::clear() {
  std::fill(voxels_.get(), voxels_.get() + voxel_count_, Voxel{0.0f, 0});
  scan_ = 0;
}

std::optional<Eigen::Vector3i> VoxelOccupancyMap::voxel_at(const Eigen::Vector3d& p_map_m) const {
  const Eigen::Vector3d g = (p_map_m - origin_m_) / resolution_m_;
  if (!(g.x() >= 0 && g.y() >= 0 && g.z() >= 0 && g.x() < size_.x() && g.y() < size_.y() && g.z() < size_.z())) {
    return std::nullopt;
  }
  return Eigen::Vector3i(static_cast<int>(g.x()), static_cast<int>(g.y()), static_cast<int>(g.z()));
}

double VoxelOccupancyMap::probability(std::size_t i) const {
  return 1.0 / (1.0 + std::exp(-static_cast<double>(voxels_[i].log_odds)));
}

ScanInsertStats VoxelOccupancyMap::insert_scan(const PointCloud& cloud_sensor, const Eigen::Isometry3d& T_map_sensor) {
  ScanInsertStats stats;
  const Eigen::Vector3d origin_map = T_map_sensor * cloud_sensor.sensor_origin;
  if (!origin_map.allFinite()) throw std::invalid_argument("occupancy: the sensor origin is not finite");
  if (!voxel_at(origin_map)) {
    throw std::invalid_argument("occupancy: the sensor origin (" + format_number(origin_map.x()) + ", " +
                                format_number(origin_map.y()) + ", " + format_number(origin_map.z()) +
                                ") m lies outside the map bounds [" + format_number(origin_m_.x()) + ", " +
                                format_number(origin_m_.x() + size_.x() * resolution_m_) + "] x [" +
                                format_number(origin_m_.y()) + ", " + format_number(origin_m_.y() + size_.y() * resolution_m_) +
                                "] x [" + format_number(origin_m_.z()) + ", " +
                                format_number(origin_m_.z() + size_.z() * resolution_m_) + "] m");
  }
  if (++scan_ == 0) {  // 2^32 scans later: restart the stamps rather than confuse scans
    for (std::size_t i = 0; i < voxel_count_; ++i) voxels_[i].scan = voxels_[i].scan != 0 ? 1u : 0u;
    scan_ = 2;
  }
  const Eigen::Vector3d o = (origin_map - origin_m_) / resolution_m_;  // grid units
  const Eigen::Vector3d size = size_.cast<double>();
  const double max_range = model_.max_range_m / resolution_m_;
  const Eigen::Matrix3d R = T_map_sensor.linear();
  const Eigen::Vector3d t = T_map_sensor.translation();

  // Pass 1, hits: a voxel holding an endpoint is occupied for this scan, whatever rays pass it.
  ray_ends_.clear();
  ray_ends_.reserve(cloud_sensor.points.size());
  for (const Eigen::Vector3f& p : cloud_sensor.points) {
    if (!p.allFinite()) {
      ++stats.invalid_points;
      continue;
    }
    ++stats.rays;
    const Eigen::Vector3d end = ((R * p.cast<double>() + t) - origin_m_) / resolution_m_;
    Eigen::Vector3d d = end - o;
    double reach = 1.0;  // fraction of the ray inside max range and the grid
    const double length = d.norm();
    if (length > max_range) reach = max_range / length;
    for (int a = 0; a < 3; ++a) {
      if (d[a] > 0) reach = std::min(reach, (size[a] - o[a]) / d[a]);
      else if (d[a] < 0) reach = std::min(reach, -o[a] / d[a]);
    }
    if (reach >= 1.0) {
      const Eigen::Vector3i v = end.cast<int>();  // end is inside: non-negative, so truncation floors
      Voxel& voxel = voxels_[index(v)];
      if (voxel.scan != scan_) {
        voxel.log_odds = std::min(l_max_, voxel.log_odds + l_hit_);
        voxel.scan = scan_;
        ++stats.voxels_hit;
      }
      ++stats.hits;
      ray_ends_.push_back({end, true});
    } else {
      ++stats.cut_rays;
      ray_ends_.push_back({o + d * (reach * (1.0 - 1e-9)), false});
    }
  }
  // Pass 2, misses: every voxel a ray passed through before its end, once per scan.
  for (const RayEnd& r : ray_ends_) trace_misses(o, r.end, r.hit, stats);
  return stats;
}

// 3D DDA (Amanatides & Woo 1987) from `from` to `to` in grid units. It steps exactly as many
// times as the end voxel is away along each axis, so rounding cannot carry it past the end.
void VoxelOccupancyMap::trace_misses(const Eigen::Vector3d& from, const Eigen::Vector3d& to, bool skip_last,
                                     ScanInsertStats& stats) {
  Eigen::Vector3i v, step, remaining;
  Eigen::Vector3d t_max, t_delta;
  const Eigen::Vector3d d = to - from;
  const std::int64_t stride[3] = {1, size_.x(), static_cast<std::int64_t>(size_.x()) * size_.y()};
  for (int a = 0; a < 3; ++a) {
    v[a] = std::clamp(static_cast<int>(std::floor(from[a])), 0, size_[a] - 1);
    const int last = std::clamp(static_cast<int>(std::floor(to[a])), 0, size_[a] - 1);
    if (d[a] > 0) {
      step[a] = 1;
      t_delta[a] = 1.0 / d[a];
      t_max[a] = (v[a] + 1 - from[a]) / d[a];
    } else if (d[a] < 0) {
      step[a] = -1;
      t_delta[a] = -1.0 / d[a];
      t_max[a] = (v[a] - from[a]) / d[a];
    } else {
      step[a] = 0;
      t_delta[a] = t_max[a] = std::numeric_limits<double>::infinity();
    }
    remaining[a] = step[a] == 0 ? 0 : std::max(0, (last - v[a]) * step[a]);
  }
  std::int64_t i = static_cast<std::int64_t>(index(v));
  int left = remaining.sum();
  while (true) {
    if (left == 0 && skip_last) return;
    Voxel& voxel = voxels_[static_cast<std::size_t>(i)];
    if (voxel.scan != scan_) {
      voxel.log_odds = std::max(l_min_, voxel.log_odds + l_miss_);
      voxel.scan = scan_;
      ++stats.voxels_missed;
    }
    if (left == 0) return;
    int a = -1;
    for (int k = 0; k < 3; ++k) {
      if (remaining[k] > 0 && (a < 0 || t_max[k] < t_max[a])) a = k;
    }
    i += step[a] * stride[a];
    t_max[a] += t_delta[a];
    --remaining[a];
    --left;
  }
}

}  // namespace semmap::occupancy
