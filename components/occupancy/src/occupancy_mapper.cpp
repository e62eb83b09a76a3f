#include "semmap/occupancy/occupancy_mapper.hpp"

#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include "semmap/core/format.hpp"

namespace semmap::occupancy {
namespace {

constexpr double kPlanarTolerance_m = 1e-6;

double rotation_angle_rad(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

void add_to(ScanInsertStats& total, const ScanInsertStats& s) {
  total.rays += s.rays;
  total.invalid_points += s.invalid_points;
  total.hits += s.hits;
  total.cut_rays += s.cut_rays;
  total.voxels_hit += s.voxels_hit;
  total.voxels_missed += s.voxels_missed;
}

}  // namespace

std::optional<OptionError> OccupancyOptions::Validate() const {
  if (!(std::isfinite(resolution_m) && resolution_m > 0)) return require_positive("resolution_m", resolution_m);
  if (auto e = model.Validate()) return e;
  if (auto e = band.Validate()) return e;
  if (auto e = ground.Validate()) return e;
  if (sensor_height_m && !(std::isfinite(*sensor_height_m) && *sensor_height_m > 0)) {
    return require_positive("sensor_height_m", *sensor_height_m);
  }
  if (auto e = require_positive("max_height_m", max_height_m)) return e;
  if (max_height_m < band.h_max_m) {
    return OptionError{"max_height_m", "must be at least h_max_m (got " + format_number(max_height_m) + " < " +
                                           format_number(band.h_max_m) + ")"};
  }
  if (auto e = require_non_negative("margin_m", margin_m)) return e;
  if (auto e = require_non_negative("grow_margin_m", grow_margin_m)) return e;
  if (auto e = require_positive("max_memory_mb", max_memory_mb)) return e;
  if (auto e = require_non_negative("rebuild_translation_m", rebuild_translation_m)) return e;
  if (auto e = require_non_negative("rebuild_rotation_rad", rebuild_rotation_rad)) return e;
  return std::nullopt;
}

OccupancyMapper::OccupancyMapper(const OccupancyOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("occupancy: " + e->field + ": " + e->rule);
}

void OccupancyMapper::add_keyframe(std::int64_t stamp_ns, PointCloud cloud_sensor, const Eigen::Isometry3d& T_map_sensor) {
  if (!T_map_sensor.matrix().allFinite()) {
    throw std::invalid_argument("occupancy: keyframe " + std::to_string(stamp_ns) + " ns has a pose that is not finite");
  }
  if (!cloud_sensor.sensor_origin.allFinite()) {
    throw std::invalid_argument("occupancy: keyframe " + std::to_string(stamp_ns) + " ns has a sensor origin that is not finite");
  }
  keyframes_[stamp_ns] = Held{std::move(cloud_sensor), T_map_sensor, std::nullopt};
}

std::size_t OccupancyMapper::set_poses(const Trajectory& poses_map) {
  std::size_t matched = 0;
  for (const PoseStamped& pose : poses_map) {
    const auto it = keyframes_.find(pose.stamp_ns);
    if (it == keyframes_.end() || !pose.T_frame_body.matrix().allFinite()) continue;
    it->second.T_map_sensor = pose.T_frame_body;
    ++matched;
  }
  return matched;
}

Bounds3 OccupancyMapper::reach(const Held& k) const {
  const Eigen::Vector3d origin = k.T_map_sensor * k.cloud.sensor_origin;
  Eigen::Vector3d lo = origin, hi = origin;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(options_.model.max_range_m);
  for (const Eigen::Vector3f& p : k.cloud.points) {
    if (!p.allFinite()) continue;
    const Eigen::Vector3d q = k.T_map_sensor * p.cast<double>();
    lo = lo.cwiseMin(q.cwiseMax(origin - r));
    hi = hi.cwiseMax(q.cwiseMin(origin + r));
  }
  Bounds3 b{lo, hi};
  if (planar_) {
    b.min_m.z() = b.max_m.z() = 0.0;
  } else if (ground_) {
    double floor_lo = std::numeric_limits<double>::infinity(), floor_hi = -floor_lo;
    for (double x : {lo.x(), hi.x()}) {
      for (double y : {lo.y(), hi.y()}) {
        floor_lo = std::min(floor_lo, ground_->plane.floor_z_m(x, y));
        floor_hi = std::max(floor_hi, ground_->plane.floor_z_m(x, y));
      }
    }
    float bend = 0.0f;  // the tiles' largest correction
    for (float c : ground_->correction_m) bend = std::max(bend, std::abs(c));
    floor_lo -= bend;
    floor_hi += bend;
    // Two voxels under the floor so that the floor's own hits land in the grid.
    b.min_m.z() = floor_lo - 2 * options_.resolution_m;
    b.max_m.z() = std::max(floor_hi + options_.max_height_m, origin.z() + options_.resolution_m);
  }
  return b;
}

bool OccupancyMapper::inside_grid(const Bounds3& b) const {
  if (!map_) return false;
  const Eigen::Vector3d lo = map_->origin_m();
  const Eigen::Vector3d hi = lo + map_->size().cast<double>() * map_->resolution_m();
  // x-y must fit; z is the floor band, which only a strongly tilted floor would push out.
  return b.min_m.x() >= lo.x() && b.min_m.y() >= lo.y() && b.max_m.x() <= hi.x() && b.max_m.y() <= hi.y();
}

void OccupancyMapper::rebuild(OccupancyUpdate& update, double extra_margin_m) {
  map_.reset();  // free the old grid before allocating the new one
  planar_ = true;
  for (const auto& [stamp, k] : keyframes_) {
    if (std::abs((k.T_map_sensor * k.cloud.sensor_origin).z()) > kPlanarTolerance_m) planar_ = false;
    for (std::size_t i = 0; planar_ && i < k.cloud.points.size(); ++i) {
      if (std::abs((k.T_map_sensor * k.cloud.points[i].cast<double>()).z()) > kPlanarTolerance_m) planar_ = false;
    }
    if (!planar_) break;
  }
  ground_.reset();
  const Held& first = keyframes_.begin()->second;
  if (!planar_ && options_.sensor_height_m) {
    ground_ = Floor::of_plane(
        GroundPlane::horizontal((first.T_map_sensor * first.cloud.sensor_origin).z() - *options_.sensor_height_m));
  } else if (!planar_) {
    std::vector<Eigen::Vector3d> candidates;
    for (const auto& [stamp, k] : keyframes_) {
      const Eigen::Vector3d origin = k.T_map_sensor * k.cloud.sensor_origin;
      for (const Eigen::Vector3f& p : k.cloud.points) {
        if (!p.allFinite()) continue;
        const Eigen::Vector3d q = k.T_map_sensor * p.cast<double>();
        if (q.z() < origin.z() - options_.ground.min_below_sensor_m) candidates.push_back(q);
      }
    }
    ground_ = estimate_floor(candidates, options_.ground, options_.limits);
    if (!ground_) {
      throw std::runtime_error("occupancy: no floor found among the " + std::to_string(candidates.size()) +
                               " points below the sensors (a near-level plane with at least " +
                               std::to_string(options_.ground.min_inliers) + " points); give sensor_height_m");
    }
  }
  Bounds3 bounds{Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()),
                 Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity())};
  for (const auto& [stamp, k] : keyframes_) {
    const Bounds3 b = reach(k);
    bounds.min_m = bounds.min_m.cwiseMin(b.min_m);
    bounds.max_m = bounds.max_m.cwiseMax(b.max_m);
  }
  const double margin = options_.margin_m + extra_margin_m;
  bounds.min_m.head<2>().array() -= margin;
  bounds.max_m.head<2>().array() += margin;
  // The 2D grid the voxel columns make, as doubles before anything is allocated.
  const double columns_x = std::ceil((bounds.max_m.x() - bounds.min_m.x()) / options_.resolution_m) + 1.0;
  const double columns_y = std::ceil((bounds.max_m.y() - bounds.min_m.y()) / options_.resolution_m) + 1.0;
  if (!(columns_x * columns_y <= static_cast<double>(options_.limits.max_grid_cells))) {
    throw MapTooLarge("occupancy: the keyframes span " + format_number(bounds.max_m.x() - bounds.min_m.x()) + " x " +
                          format_number(bounds.max_m.y() - bounds.min_m.y()) + " m: " + format_number(columns_x) + " x " +
                          format_number(columns_y) + " cells at resolution_m " + format_number(options_.resolution_m) +
                          " m, more than the limit max_grid_cells = " + std::to_string(options_.limits.max_grid_cells),
                      std::numeric_limits<std::size_t>::max());
  }
  const auto max_bytes = static_cast<std::size_t>(options_.max_memory_mb * 1024.0 * 1024.0);
  map_ = std::make_unique<VoxelOccupancyMap>(bounds, options_.resolution_m, options_.model, max_bytes);
  for (auto& [stamp, k] : keyframes_) {
    add_to(update.rays, map_->insert_scan(k.cloud, k.T_map_sensor));
    k.T_map_sensor_traced = k.T_map_sensor;
    ++update.keyframes_inserted;
  }
  update.rebuilt = true;
  ++rebuilds_;
}

OccupancyUpdate OccupancyMapper::update() {
  const auto start = std::chrono::steady_clock::now();
  OccupancyUpdate update;
  if (keyframes_.empty()) return update;
  bool rebuild_needed = !map_;
  double extra_margin_m = 0.0;
  if (rebuild_needed) update.reason = "first keyframes";
  std::size_t moved = 0;
  double largest_move_m = 0.0, largest_turn_rad = 0.0;
  for (const auto& [stamp, k] : keyframes_) {
    if (!map_ || !k.T_map_sensor_traced) continue;
    const Eigen::Isometry3d delta = k.T_map_sensor_traced->inverse() * k.T_map_sensor;
    const double move_m = delta.translation().norm(), turn_rad = rotation_angle_rad(delta.linear());
    if (move_m > options_.rebuild_translation_m || turn_rad > options_.rebuild_rotation_rad) {
      ++moved;
      largest_move_m = std::max(largest_move_m, move_m);
      largest_turn_rad = std::max(largest_turn_rad, turn_rad);
    }
  }
  if (moved > 0) {
    rebuild_needed = true;
    update.reason = std::to_string(moved) + " keyframe(s) moved (up to " + format_number(largest_move_m) + " m, " +
                    format_number(largest_turn_rad * 180.0 / M_PI) + " deg)";
  }
  if (!rebuild_needed) {
    for (const auto& [stamp, k] : keyframes_) {
      if (!k.T_map_sensor_traced && !inside_grid(reach(k))) {
        rebuild_needed = true;
        extra_margin_m = options_.grow_margin_m;
        update.reason = "keyframe at " + std::to_string(stamp) + " ns sees beyond the map";
        break;
      }
    }
  }
  if (rebuild_needed) {
    rebuild(update, extra_margin_m);
  } else {
    for (auto& [stamp, k] : keyframes_) {
      if (k.T_map_sensor_traced) continue;
      add_to(update.rays, map_->insert_scan(k.cloud, k.T_map_sensor));
      k.T_map_sensor_traced = k.T_map_sensor;
      ++update.keyframes_inserted;
    }
  }
  update.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return update;
}

OccupancyGrid OccupancyMapper::grid() const {
  if (!map_) return OccupancyGrid{};
  return project_band(*map_, ground_, options_.band);
}

std::optional<double> OccupancyMapper::sensor_height_m() const {
  if (!ground_ || keyframes_.empty()) return std::nullopt;
  const Held& first = keyframes_.begin()->second;
  return ground_->height_m(first.T_map_sensor * first.cloud.sensor_origin);
}

Trajectory OccupancyMapper::keyframe_poses() const {
  Trajectory poses;
  for (const auto& [stamp, k] : keyframes_) poses.push_back({stamp, k.T_map_sensor});
  return poses;
}

}  // namespace semmap::occupancy
