#include "semmap/sim/route.hpp"

#include <cmath>
#include <stdexcept>

namespace semmap::sim {
namespace {

double wrap(double angle) { return std::atan2(std::sin(angle), std::cos(angle)); }

}  // namespace

RouteFollower::RouteFollower(std::vector<Eigen::Vector2d> route, double speed_mps, double turn_rate_radps) {
  if (route.size() < 2) throw std::invalid_argument("a route needs at least 2 points");
  if (speed_mps <= 0 || turn_rate_radps <= 0) throw std::invalid_argument("speed and turn rate must be > 0");
  double t = 0;
  times_.push_back(0);
  Pose2 pose{route[0].x(), route[0].y(), 0};
  for (std::size_t i = 1; i < route.size(); ++i) {
    const Eigen::Vector2d d = route[i] - route[i - 1];
    if (d.norm() < 1e-9) continue;
    const double heading = std::atan2(d.y(), d.x());
    if (legs_.empty()) pose.yaw_rad = heading;
    const double turn = std::abs(wrap(heading - pose.yaw_rad));
    if (turn > 1e-9) {
      legs_.push_back({pose, t, t + turn / turn_rate_radps, true, heading, 0});
      t += turn / turn_rate_radps;
      times_.push_back(t);
      pose.yaw_rad = heading;
    }
    legs_.push_back({pose, t, t + d.norm() / speed_mps, false, heading, d.norm()});
    t += d.norm() / speed_mps;
    times_.push_back(t);
    pose.x_m = route[i].x();
    pose.y_m = route[i].y();
  }
  if (legs_.empty()) throw std::invalid_argument("the route has no length");
}

Pose2 RouteFollower::at(double t_s) const {
  for (const Leg& leg : legs_) {
    if (t_s > leg.t1_s) continue;
    const double f = std::max(0.0, (t_s - leg.t0_s) / (leg.t1_s - leg.t0_s));
    Pose2 p = leg.start;
    if (leg.turning) {
      p.yaw_rad = wrap(leg.start.yaw_rad + wrap(leg.end_yaw_rad - leg.start.yaw_rad) * f);
    } else {
      p.x_m += std::cos(leg.start.yaw_rad) * leg.length_m * f;
      p.y_m += std::sin(leg.start.yaw_rad) * leg.length_m * f;
    }
    return p;
  }
  const Leg& last = legs_.back();
  Pose2 end = last.start;
  end.x_m += std::cos(last.start.yaw_rad) * last.length_m;
  end.y_m += std::sin(last.start.yaw_rad) * last.length_m;
  return end;
}

std::optional<OptionError> OdometryOptions::Validate() const {
  if (auto e = require_non_negative("translation_noise", translation_noise)) return e;
  if (auto e = require_non_negative("yaw_noise_rad_per_m", yaw_noise_rad_per_m)) return e;
  return std::nullopt;
}

OdometrySimulator::OdometrySimulator(const Pose2& start, const OdometryOptions& options)
    : estimate_(start), options_(options) {}

Pose2 OdometrySimulator::step(const Pose2& previous, const Pose2& current, std::mt19937& rng) {
  // The true step in the previous body frame, then corrupted and composed onto the estimate.
  const double dx = current.x_m - previous.x_m, dy = current.y_m - previous.y_m;
  const double c = std::cos(previous.yaw_rad), s = std::sin(previous.yaw_rad);
  const double forward = c * dx + s * dy, lateral = -s * dx + c * dy;
  const double dyaw = wrap(current.yaw_rad - previous.yaw_rad);
  const double length = std::hypot(forward, lateral);
  std::normal_distribution<double> normal(0.0, 1.0);
  const double scale = 1.0 + options_.translation_noise * normal(rng);
  const double yaw_error =
      options_.yaw_bias_rad_per_m * length + options_.yaw_noise_rad_per_m * std::sqrt(length) * normal(rng);
  const double ce = std::cos(estimate_.yaw_rad), se = std::sin(estimate_.yaw_rad);
  estimate_.x_m += scale * (ce * forward - se * lateral);
  estimate_.y_m += scale * (se * forward + ce * lateral);
  estimate_.yaw_rad = wrap(estimate_.yaw_rad + dyaw + yaw_error);
  return estimate_;
}

Eigen::Isometry3d to_isometry(const Pose2& pose, double z_m) {
  return Eigen::Translation3d(pose.x_m, pose.y_m, z_m) * Eigen::AngleAxisd(pose.yaw_rad, Eigen::Vector3d::UnitZ());
}

}  // namespace semmap::sim
