#pragma once
// A robot driving a polyline route: straight at constant speed, turning in place at the corners
// (so consecutive scans never jump in heading), and the drifting wheel odometry it would report.

#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "semmap/core/options.hpp"

namespace semmap::sim {

struct Pose2 {
  double x_m = 0, y_m = 0, yaw_rad = 0;
};

class RouteFollower {
 public:
  // Throws std::invalid_argument for fewer than 2 points or a non-positive speed.
  RouteFollower(std::vector<Eigen::Vector2d> route_m, double speed_mps, double turn_rate_radps);
  Pose2 at(double t_s) const;          // clamps to the route's end
  double duration_s() const { return times_.back(); }

 private:
  struct Leg {
    Pose2 start;
    double t0_s, t1_s;
    bool turning;
    double end_yaw_rad;  // turning legs
    double length_m;     // straight legs
  };
  std::vector<Leg> legs_;
  std::vector<double> times_;
};

struct OdometryOptions {
  double translation_noise = 0.01;     // relative error of each step's length (1 sigma)
  double yaw_noise_rad_per_m = 0.002;  // heading error per metre driven (1 sigma)
  double yaw_bias_rad_per_m = 0.001;   // a steady curl, as uneven wheels give

  std::optional<OptionError> Validate() const;
};

// Integrates true motion into drifting odometry, step by step.
class OdometrySimulator {
 public:
  OdometrySimulator(const Pose2& start, const OdometryOptions& options);
  // The odometry pose after the robot moved from `previous` to `current` (true poses).
  Pose2 step(const Pose2& previous, const Pose2& current, std::mt19937& rng);

 private:
  Pose2 estimate_;
  OdometryOptions options_;
};

Eigen::Isometry3d to_isometry(const Pose2& pose, double z_m);

}  // namespace semmap::sim
