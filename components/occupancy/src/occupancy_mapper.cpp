#include "semmap/occupancy/occupancy_mapper.hpp"

#include <algorithm>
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

// Cells of the 2D grid over [lo, hi] widened by margin_m, as doubles before anything is allocated.
struct GridExtent {
  Eigen::Vector2d span_m;
  double columns_x = 0.0, columns_y = 0.0;
  double cells() const { return columns_x * columns_y; }
};

GridExtent grid_extent(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double margin_m, double resolution_m) {
  GridExtent e;
  e.span_m = (hi.array() + margin_m) - (lo.array() - margin_m);  // as the grid's bounds are widened
  e.columns_x = std::ceil(e.span_m.x() / resolution_m) + 1.0;
  e.columns_y = std::ceil(e.span_m.y() / resolution_m) + 1.0;
  return e;
}

bool fits(const GridExtent& e, const ResourceLimits& limits) {
  return e.cells() <= static_cast<double>(limits.max_grid_cells);  // false for NaN too
}

std::string too_large(const GridExtent& e, double resolution_m, const ResourceLimits& limits) {
  return "the keyframes span " + format_number(e.span_m.x()) + " x " + format_number(e.span_m.y()) + " m: " +
         format_number(e.columns_x) + " x " + format_number(e.columns_y) + " cells at resolution_m " +
         format_number(resolution_m) + " m, more than the limit max_grid_cells = " + std::to_string(limits.max_grid_cells);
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
  Held held;
  held.cloud = std::move(cloud_sensor);
  held.T_map_sensor = T_map_sensor;
  keyframes_[KeyframeKey{stamp_ns, arrivals_++}] = std::move(held);
}

std::size_t OccupancyMapper::set_poses(const Trajectory& poses_map) {
  std::size_t matched = 0;
  std::map<std::int64_t, std::size_t> seen;  // poses of each stamp so far
  for (const PoseStamped& pose : poses_map) {
    auto it = keyframes_.lower_bound(KeyframeKey{pose.stamp_ns, 0});
    for (std::size_t skip = seen[pose.stamp_ns]++; skip > 0 && it != keyframes_.end() && it->first.stamp_ns == pose.stamp_ns; --skip) ++it;
    if (it == keyframes_.end() || it->first.stamp_ns != pose.stamp_ns || !pose.T_frame_body.matrix().allFinite()) continue;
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

void OccupancyMapper::update_reach_xy(Held& k) const {
  if (k.T_map_sensor_reached && k.T_map_sensor_reached->matrix() == k.T_map_sensor.matrix()) return;
  const Bounds3 b = reach(k);
  k.reach_min_m = b.min_m.head<2>();
  k.reach_max_m = b.max_m.head<2>();
  k.T_map_sensor_reached = k.T_map_sensor;
}

bool OccupancyMapper::admit_keyframes(OccupancyUpdate& update) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector2d hi = -lo;
  if (!options_.drop_keyframes_over_limit) {  // refused whole, naming the extent of them all
    for (auto& [stamp, k] : keyframes_) {
      update_reach_xy(k);
      lo = lo.cwiseMin(k.reach_min_m);
      hi = hi.cwiseMax(k.reach_max_m);
    }
    const GridExtent extent = grid_extent(lo, hi, options_.margin_m, options_.resolution_m);
    if (!fits(extent, options_.limits)) {
      throw MapTooLarge("occupancy: " + too_large(extent, options_.resolution_m, options_.limits),
                        std::numeric_limits<std::size_t>::max());
    }
    return false;
  }
  std::vector<KeyframeKey> over;
  // The mapped keyframes first: a new one must not evict what the map already shows.
  for (const bool traced : {true, false}) {
    for (auto& [key, k] : keyframes_) {
      if (k.T_map_sensor_traced.has_value() != traced) continue;
      update_reach_xy(k);
      const Eigen::Vector2d with_lo = lo.cwiseMin(k.reach_min_m), with_hi = hi.cwiseMax(k.reach_max_m);
      const GridExtent extent = grid_extent(with_lo, with_hi, options_.margin_m, options_.resolution_m);
      if (fits(extent, options_.limits)) {
        lo = with_lo;
        hi = with_hi;
        continue;
      }
      update.rejected.push_back({key.stamp_ns, too_large(extent, options_.resolution_m, options_.limits)});
      over.push_back(key);
    }
  }
  bool traced_dropped = false;
  for (const KeyframeKey& key : over) {
    traced_dropped = traced_dropped || keyframes_.at(key).T_map_sensor_traced.has_value();
    keyframes_.erase(key);
  }
  std::sort(update.rejected.begin(), update.rejected.end(),
            [](const RejectedKeyframe& a, const RejectedKeyframe& b) { return a.stamp_ns < b.stamp_ns; });
  return traced_dropped;
}

bool OccupancyMapper::inside_grid(const Bounds3& b) const {
  if (!map_) return false;
  const Eigen::Vector3d lo = map_->origin_m();
  const Eigen::Vector3d hi = lo + map_->size().cast<double>() * map_->resolution_m();
  // x-y must fit; z is the floor band, which only a strongly tilted floor would push out.
  return b.min_m.x() >= lo.x() && b.min_m.y() >= lo.y() && b.max_m.x() <= hi.x() && b.max_m.y() <= hi.y();
}

void OccupancyMapper::rebuild(OccupancyUpdate& update, double extra_margin_m) {
  // A refusal below (no floor, the floor's tiles, the voxels' memory) leaves the mapper as it was.
  struct Restore {
    OccupancyMapper& m;
    bool planar;
    std::optional<Floor> ground;
    bool done = false;
    ~Restore() {
      if (done) return;
      m.planar_ = planar;
      m.ground_ = std::move(ground);
    }
  } restore{*this, planar_, ground_};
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
  // admit_keyframes() checked the extent with margin_m; the growth margin only spares rebuilds,
  // so it is left out where it alone would pass the limit.
  if (!fits(grid_extent(bounds.min_m.head<2>(), bounds.max_m.head<2>(), options_.margin_m + extra_margin_m,
                        options_.resolution_m),
            options_.limits)) {
    extra_margin_m = 0.0;
  }
  const double margin = options_.margin_m + extra_margin_m;
  const GridExtent extent = grid_extent(bounds.min_m.head<2>(), bounds.max_m.head<2>(), margin, options_.resolution_m);
  if (!fits(extent, options_.limits)) {
    throw MapTooLarge("occupancy: " + too_large(extent, options_.resolution_m, options_.limits),
                      std::numeric_limits<std::size_t>::max());
  }
  bounds.min_m.head<2>().array() -= margin;
  bounds.max_m.head<2>().array() += margin;
  const auto max_bytes = static_cast<std::size_t>(options_.max_memory_mb * 1024.0 * 1024.0);
  // The old grid is freed before the new one is allocated, but kept when the new one will be refused.
  if (VoxelOccupancyMap::bytes_needed(bounds, options_.resolution_m) <= max_bytes) map_.reset();
  map_ = std::make_unique<VoxelOccupancyMap>(bounds, options_.resolution_m, options_.model, max_bytes);
  restore.done = true;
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
  const bool traced_dropped = admit_keyframes(update);  // before anything below changes
  if (keyframes_.empty()) return update;
  bool rebuild_needed = !map_ || traced_dropped;
  double extra_margin_m = 0.0;
  if (!map_) {
    update.reason = "first keyframes";
  } else if (traced_dropped) {
    update.reason = "a mapped keyframe moved beyond the cell limit and was dropped";
  }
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
      if (!k.T_map_sensor_traced && !inside_grid(Bounds3{{k.reach_min_m.x(), k.reach_min_m.y(), 0.0},
                                                         {k.reach_max_m.x(), k.reach_max_m.y(), 0.0}})) {
        rebuild_needed = true;
        extra_margin_m = options_.grow_margin_m;
        update.reason = "keyframe at " + std::to_string(stamp.stamp_ns) + " ns sees beyond the map";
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
  for (const auto& [key, k] : keyframes_) poses.push_back({key.stamp_ns, k.T_map_sensor});
  return poses;
}

}  // namespace semmap::occupancy
