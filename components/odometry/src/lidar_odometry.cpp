#include "semmap/odometry/lidar_odometry.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <span>
#include <stdexcept>

#include "semmap/core/cloud_filters.hpp"

namespace semmap::odometry {
namespace {

double rotation_angle_rad(const Eigen::Isometry3d& T) { return Eigen::AngleAxisd(T.linear()).angle(); }

Eigen::Isometry3d orthonormalised(const Eigen::Isometry3d& T) {
  Eigen::Isometry3d out = T;
  out.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
  return out;
}

// The registration covariance made usable as a pose-graph edge: an additive floor on every axis
// (planar registration leaves z, roll, pitch at zero) and a fallback for a singular Hessian.
Covariance6 edge_covariance(const Covariance6& registration, const LidarOdometryOptions& o) {
  Covariance6 c = registration;
  if (!c.allFinite()) {
    // No information from the registration: a weak edge, as uncertain as the motion prior.
    c.setZero();
    c.diagonal().head<3>().setConstant(o.prior_sigma_translation_m * o.prior_sigma_translation_m);
    c.diagonal().tail<3>().setConstant(o.prior_sigma_rotation_rad * o.prior_sigma_rotation_rad);
  }
  c.diagonal().head<3>().array() += o.edge_sigma_min_translation_m * o.edge_sigma_min_translation_m;
  c.diagonal().tail<3>().array() += o.edge_sigma_min_rotation_rad * o.edge_sigma_min_rotation_rad;
  return 0.5 * (c + c.transpose());
}

}  // namespace

std::optional<OptionError> LidarOdometryOptions::Validate() const {
  if (auto e = registration.Validate()) {
    e->field = "registration." + e->field;
    return e;
  }
  if (auto e = require_non_negative("min_range_m", min_range_m)) return e;
  if (!(max_range_m > min_range_m)) {
    return OptionError{"max_range_m", "must be > min_range_m (got " + std::to_string(max_range_m) + ")"};
  }
  if (auto e = require_non_negative("voxel_m", voxel_m)) return e;
  if (auto e = require_positive("keyframe_translation_m", keyframe_translation_m)) return e;
  if (auto e = require_in_range("keyframe_rotation_rad", keyframe_rotation_rad, 1e-6, M_PI)) return e;
  if (auto e = require_in_range("local_map_keyframes", local_map_keyframes, 1, 1000)) return e;
  if (auto e = require_positive("prior_sigma_translation_m", prior_sigma_translation_m)) return e;
  if (auto e = require_positive("prior_sigma_rotation_rad", prior_sigma_rotation_rad)) return e;
  if (auto e = require_positive("edge_sigma_min_translation_m", edge_sigma_min_translation_m)) return e;
  if (auto e = require_positive("edge_sigma_min_rotation_rad", edge_sigma_min_rotation_rad)) return e;
  if (auto e = require_in_range("d2d_max_score_loss", d2d_max_score_loss, 0.0, 1.0)) return e;
  if (auto e = require_in_range("still_seed_turn_rad", still_seed_turn_rad, 0.0, M_PI)) return e;
  if (auto e = correlative.Validate()) {
    e->field = "correlative." + e->field;
    return e;
  }
  if (auto e = require_non_negative("coarse_level_without_wheel_m", coarse_level_without_wheel_m)) return e;
  if (auto e = floor.Validate()) {
    e->field = "floor." + e->field;
    return e;
  }
  if (!registration.planar) {
    if (auto e = scan_registration().Validate()) {
      if (e->field == "resolutions_m") e->field = "resolutions_3d_m";
      else if (e->field == "coarse_tolerance_factor") e->field = "coarse_tolerance_factor_3d";
      else e->field = "registration." + e->field;
      return e;
    }
  }
  return std::nullopt;
}

RegistrationOptions LidarOdometryOptions::scan_registration() const {
  RegistrationOptions r = registration;
  if (!r.planar) {
    r.resolutions_m = resolutions_3d_m;
    r.coarse_tolerance_factor = coarse_tolerance_factor_3d;
  }
  return r;
}

LidarOdometry::LidarOdometry(const LidarOdometryOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("odometry: " + e->field + ": " + e->rule);
  options_.registration = options_.scan_registration();
  // Only a level coarser than the first: with resolutions that start at it or coarser, it adds nothing.
  has_coarse_level_ = !options_.registration.planar && options_.coarse_level_without_wheel_m > 0 &&
                      options_.coarse_level_without_wheel_m > options_.registration.resolutions_m.front();
  if (has_coarse_level_) grid_options_.push_back(grid_options_for(options_.registration, options_.coarse_level_without_wheel_m));
  for (double r : options_.registration.resolutions_m) grid_options_.push_back(grid_options_for(options_.registration, r));
}

PointCloud LidarOdometry::filtered(const PointCloud& scan_sensor) const {
  PointCloud scan = crop_range(scan_sensor, options_.min_range_m, options_.max_range_m);
  scan = voxel_filter(scan, options_.voxel_m);
  scan.frame_id = "sensor";
  return scan;
}

Eigen::Isometry3d LidarOdometry::prediction(const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) const {
  // Wheel increment when available, else constant velocity, else standing still.
  Eigen::Isometry3d predicted = T_odom_last_.value_or(Eigen::Isometry3d::Identity());
  if (T_odom_last_ && wheel_T_odom_sensor && wheel_last_) {
    predicted = *T_odom_last_ * (wheel_last_->inverse() * *wheel_T_odom_sensor);
  } else if (T_odom_last_ && T_odom_before_) {
    predicted = *T_odom_last_ * (T_odom_before_->inverse() * *T_odom_last_);
  }
  return orthonormalised(predicted);
}

bool LidarOdometry::searches_correlatively(const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) const {
  return options_.correlative_2d && options_.registration.planar && !wheel_T_odom_sensor && map_raster_;
}

std::vector<CorrelativeResult> LidarOdometry::candidates(const PointCloud& scan_sensor,
                                                         const CorrelativeCandidateOptions& candidates) const {
  if (!T_odom_last_ || !searches_correlatively(std::nullopt)) return {};
  const PointCloud scan = filtered(scan_sensor);
  if (scan.empty()) return {};
  const Eigen::Isometry3d predicted = prediction(std::nullopt);
  std::vector<CorrelativeResult> answers = correlative_candidates_2d(scan, *map_raster_, predicted, candidates);
  if (options_.still_seed_turn_rad > 0 && rotation_angle_rad(T_odom_last_->inverse() * predicted) > options_.still_seed_turn_rad) {
    CorrelativeCandidateOptions one = candidates;
    one.count = 1;
    const std::vector<CorrelativeResult> still = correlative_candidates_2d(scan, *map_raster_, *T_odom_last_, one);
    const auto apart = [&](const CorrelativeResult& a) {
      const Eigen::Isometry3d d = a.T_map_scan.inverse() * still.front().T_map_scan;
      return d.translation().norm() >= candidates.min_separation_m || rotation_angle_rad(d) >= candidates.min_separation_rad;
    };
    if (!still.empty() && std::all_of(answers.begin(), answers.end(), apart)) answers.push_back(still.front());
  }
  return answers;
}

OdometryStep LidarOdometry::process(const PointCloud& scan_sensor,
                                    const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) {
  return process_impl(scan_sensor, wheel_T_odom_sensor, nullptr);
}

OdometryStep LidarOdometry::process_from(const PointCloud& scan_sensor, const CorrelativeResult& match) {
  return process_impl(scan_sensor, std::nullopt, &match);
}

OdometryStep LidarOdometry::process_impl(const PointCloud& scan_sensor,
                                         const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor,
                                         const CorrelativeResult* given_match) {
  const auto start = std::chrono::steady_clock::now();
  OdometryStep step;
  step.stamp_ns = scan_sensor.stamp_ns;
  const PointCloud scan = filtered(scan_sensor);
  step.points = scan.size();
  const Eigen::Isometry3d predicted = prediction(wheel_T_odom_sensor);
  step.T_odom_sensor_predicted = predicted;
  step.T_odom_sensor_matched = predicted;
  const bool wheel_last_before = wheel_last_.has_value();
  // A scan without a wheel pose ends the chain: the next increment must start at a scan that had one.
  wheel_last_ = wheel_T_odom_sensor;

  if (!T_odom_last_) {  // the first scan defines the odometry frame
    step.T_odom_sensor = Eigen::Isometry3d::Identity();
    step.message = "first scan";
    if (scan.empty()) {
      step.message = "first scan has no points in range; waiting for one that does";
      step.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
      return step;
    }
    T_odom_last_ = step.T_odom_sensor;
    add_keyframe(scan, scan_sensor.stamp_ns, step);
    step.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return step;
  }

  step.T_odom_sensor = predicted;
  RegistrationResult result;
  if (scan.empty()) {
    result.message = "no points in range";
  } else {
    // The coarse level only where the prediction is constant velocity (see prediction()).
    const bool wheel_predicted = wheel_T_odom_sensor && wheel_last_before;
    const std::size_t first_level = has_coarse_level_ && wheel_predicted ? 1 : 0;
    std::vector<NdtGrid> scan_grids;
    scan_grids.reserve(grid_options_.size() - first_level);
    const std::optional<double> floor_z_m = options_.floor_cells_height_only && !options_.registration.planar
                                                ? estimate_floor_z(scan, options_.floor)
                                                : std::nullopt;
    for (std::size_t k = first_level; k < grid_options_.size(); ++k) {
      NdtGridOptions level = grid_options_[k];
      level.floor_z_m = floor_z_m;
      scan_grids.emplace_back(scan, level);
    }
    const std::span<const NdtGrid> map_grids = std::span<const NdtGrid>(*map_grids_).subspan(first_level);
    const auto prior_at = [&](const Eigen::Isometry3d& T) -> std::optional<RegistrationPrior> {
      if (!options_.use_prior) return std::nullopt;
      RegistrationPrior p;
      p.T_target_source = T;
      p.covariance.setZero();
      p.covariance.diagonal().head<3>().setConstant(options_.prior_sigma_translation_m * options_.prior_sigma_translation_m);
      p.covariance.diagonal().tail<3>().setConstant(options_.prior_sigma_rotation_rad * options_.prior_sigma_rotation_rad);
      return p;
    };
    // The prior sits at D2D's initial guess: the prediction, or the correlative search's answer.
    Eigen::Isometry3d initial = predicted;
    if (searches_correlatively(wheel_T_odom_sensor)) {
      const CorrelativeResult match = given_match ? *given_match : correlative_match_2d(scan, *map_raster_, predicted);
      if (match.found) {
        initial = match.T_map_scan;
        step.T_odom_sensor_matched = initial;
        step.match_score = match.score;
      }
    }
    result = register_d2d(scan_grids, map_grids, initial, options_.registration, prior_at(initial));
    // D2D refines the search's answer within a cell; one that walks off to a pose the raster scores
    // clearly worse has left the right basin (seen on csail: 1 deg from the search, 12-17 deg after
    // D2D), so the search's answer is kept.
    if (step.match_score >= 0 && result.T_target_source.matrix().allFinite() &&
        correlative_score_2d(scan, *map_raster_, result.T_target_source) < step.match_score - options_.d2d_max_score_loss) {
      result.T_target_source = initial;
      result.message = "D2D left the correlative match (raster score fell by more than d2d_max_score_loss); match kept";
      step.d2d_rejected = true;
    }
  }
  step.converged = result.converged;
  step.iterations = result.iterations;
  step.score = result.score;
  step.message = result.message;
  const bool usable = result.pairs > 0 && result.T_target_source.matrix().allFinite();
  if (usable) {
    step.registered = true;
    step.T_odom_sensor = orthonormalised(result.T_target_source);
    step.covariance = result.covariance;
  } else {
    step.covariance.setZero();
    step.covariance.diagonal().setConstant(std::numeric_limits<double>::infinity());
  }
  T_odom_before_ = T_odom_last_;
  T_odom_last_ = step.T_odom_sensor;

  const Eigen::Isometry3d T_keyframe_sensor = T_odom_keyframe_.inverse() * step.T_odom_sensor;
  if (usable && (T_keyframe_sensor.translation().norm() > options_.keyframe_translation_m ||
                 rotation_angle_rad(T_keyframe_sensor) > options_.keyframe_rotation_rad)) {
    add_keyframe(scan, scan_sensor.stamp_ns, step);
  }
  step.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return step;
}

void LidarOdometry::add_keyframe(const PointCloud& scan, std::int64_t stamp_ns, OdometryStep& step) {
  Keyframe keyframe;
  keyframe.id = next_keyframe_id_++;
  keyframe.stamp_ns = stamp_ns;
  keyframe.T_odom_sensor = step.T_odom_sensor;
  if (keyframe.id > 0) keyframe.covariance_from_previous = edge_covariance(step.covariance, options_);
  keyframe.cloud = scan;
  keyframe.cloud.stamp_ns = stamp_ns;
  T_odom_keyframe_ = step.T_odom_sensor;
  local_keyframes_odom_.push_back(transformed(scan, step.T_odom_sensor, "odom"));
  while (local_keyframes_odom_.size() > static_cast<std::size_t>(options_.local_map_keyframes)) {
    local_keyframes_odom_.pop_front();
  }
  rebuild_local_map();
  step.keyframe = std::move(keyframe);
}

void LidarOdometry::rebuild_local_map() {
  PointCloud map;
  map.frame_id = "odom";
  for (const auto& cloud : local_keyframes_odom_) append(map, cloud);
  auto grids = std::make_shared<std::vector<NdtGrid>>();
  for (const auto& go : grid_options_) grids->emplace_back(map, go);
  map_grids_ = std::move(grids);
  if (options_.correlative_2d && options_.registration.planar) {
    std::vector<const PointCloud*> keyframes;
    for (const auto& cloud : local_keyframes_odom_) keyframes.push_back(&cloud);
    map_raster_ = std::make_shared<const LikelihoodGrid2D>(map, keyframes, options_.correlative);
  }
}

}  // namespace semmap::odometry
