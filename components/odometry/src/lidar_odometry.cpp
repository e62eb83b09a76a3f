#include "semmap/odometry/lidar_odometry.hpp"

#include <chrono>
#include <cmath>
#include <stdexcept>

#include "semmap/core/cloud_filters.hpp"

namespace semmap::odometry {
namespace {

// Yaw offset of the extra planar seeds (rad): ~ the registration's basin, half a CARMEN scan's turn.
constexpr double kPlanarYawSeedRad = 0.35;
// ... and of the seeds moved along the sensor's heading (m).
constexpr double kPlanarForwardSeedM = 0.6;
// ... and the factor by which another seed's D2D score must exceed the prediction's (unitless).
constexpr double kPlanarSeedMargin = 1.3;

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
  return std::nullopt;
}

LidarOdometry::LidarOdometry(const LidarOdometryOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("odometry: " + e->field + ": " + e->rule);
  for (double r : options_.registration.resolutions_m) grid_options_.push_back(grid_options_for(options_.registration, r));
}

OdometryStep LidarOdometry::process(const PointCloud& scan_sensor,
                                    const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) {
  const auto start = std::chrono::steady_clock::now();
  OdometryStep step;
  step.stamp_ns = scan_sensor.stamp_ns;
  PointCloud scan = crop_range(scan_sensor, options_.min_range_m, options_.max_range_m);
  scan = voxel_filter(scan, options_.voxel_m);
  scan.frame_id = "sensor";
  step.points = scan.size();

  // Prediction: wheel increment when available, else constant velocity, else standing still.
  Eigen::Isometry3d predicted = T_odom_last_.value_or(Eigen::Isometry3d::Identity());
  if (T_odom_last_ && wheel_T_odom_sensor && wheel_last_) {
    predicted = *T_odom_last_ * (wheel_last_->inverse() * *wheel_T_odom_sensor);
  } else if (T_odom_last_ && T_odom_before_) {
    predicted = *T_odom_last_ * (T_odom_before_->inverse() * *T_odom_last_);
  }
  predicted = orthonormalised(predicted);
  if (wheel_T_odom_sensor) wheel_last_ = *wheel_T_odom_sensor;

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
    std::vector<NdtGrid> scan_grids;
    scan_grids.reserve(grid_options_.size());
    for (const auto& go : grid_options_) scan_grids.emplace_back(scan, go);
    const auto prior_at = [&](const Eigen::Isometry3d& T) -> std::optional<RegistrationPrior> {
      if (!options_.use_prior) return std::nullopt;
      RegistrationPrior p;
      p.T_target_source = T;
      p.covariance.setZero();
      p.covariance.diagonal().head<3>().setConstant(options_.prior_sigma_translation_m * options_.prior_sigma_translation_m);
      p.covariance.diagonal().tail<3>().setConstant(options_.prior_sigma_rotation_rad * options_.prior_sigma_rotation_rad);
      return p;
    };
    result = register_d2d(scan_grids, map_grids_, predicted, options_.registration, prior_at(predicted));
    if (options_.multi_start && !wheel_T_odom_sensor) {
      // A 2D laser without wheel odometry: constant velocity is wrong whenever the robot starts or
      // stops turning or driving, by a whole scan's motion (CARMEN logs keep a scan every ~1 m or
      // ~30 deg), which is outside the registration's basin. Also start from standing still and from
      // the prediction turned by +-kPlanarYawSeedRad, and keep the best D2D score (same grids, so
      // the scores compare).
      std::vector<Eigen::Isometry3d> seeds;
      const auto turned = [](const Eigen::Isometry3d& T, double yaw) {
        Eigen::Isometry3d out = T;
        out.linear() = T.linear() * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
        return out;
      };
      const Eigen::Isometry3d still = *T_odom_last_;
      if (!predicted.isApprox(still, 1e-9)) seeds.push_back(still);
      for (const double yaw : {kPlanarYawSeedRad, -kPlanarYawSeedRad}) {
        seeds.push_back(turned(predicted, yaw));
        if (!predicted.isApprox(still, 1e-9)) seeds.push_back(turned(still, yaw));
      }
      for (const double ahead : {kPlanarForwardSeedM, -kPlanarForwardSeedM}) {
        Eigen::Isometry3d seed = still;
        seed.translation() += still.linear() * Eigen::Vector3d(ahead, 0.0, 0.0);
        seeds.push_back(seed);
        seed = predicted;
        seed.translation() += predicted.linear() * Eigen::Vector3d(ahead, 0.0, 0.0);
        seeds.push_back(seed);
      }
      // Another seed has to beat the prediction's score clearly: in a corridor standing still
      // scores about as well as driving on.
      double best_score = result.score * kPlanarSeedMargin;
      for (const Eigen::Isometry3d& seed : seeds) {
        RegistrationResult r = register_d2d(scan_grids, map_grids_, seed, options_.registration, prior_at(seed));
        if (r.pairs > 0 && r.T_target_source.matrix().allFinite() && (result.pairs == 0 || r.score > best_score)) {
          best_score = r.score;
          result = std::move(r);
        }
      }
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
  map_grids_.clear();
  for (const auto& go : grid_options_) map_grids_.emplace_back(map, go);
}

}  // namespace semmap::odometry
