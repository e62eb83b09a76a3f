#include "semmap/sim/simulation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semmap::sim {

std::optional<OptionError> SimulationOptions::Validate() const {
  if (auto e = lidar.Validate()) return OptionError{"lidar." + e->field, e->rule};
  if (auto e = odometry.Validate()) return OptionError{"odometry." + e->field, e->rule};
  if (auto e = detector.Validate()) return OptionError{"detector." + e->field, e->rule};
  if (auto e = require_positive("speed_mps", speed_mps)) return e;
  if (auto e = require_positive("turn_rate_radps", turn_rate_radps)) return e;
  if (auto e = require_in_range("robots", robots, 1, 32)) return e;
  if (auto e = require_in_range("first_robot", first_robot, 0, 31)) return e;
  if (auto e = require_non_negative("duration_s", duration_s)) return e;
  return std::nullopt;
}

std::int64_t Simulation::stamp_ns(std::size_t i, double period_s) {
  // Simulated time starts at 1 s so that no stamp is 0.
  return 1'000'000'000LL + std::llround(static_cast<double>(i) * period_s * 1e9);
}

Simulation::Simulation(const BuiltWorld& world, const SimulationOptions& options)
    : world_(world),
      options_(options),
      raycaster_(world.boxes),
      people_(options.people ? world.world.people : PeopleOptions{}, options.seed ? options.seed : world.world.seed) {
  if (auto e = options.Validate()) throw std::invalid_argument(e->field + ": " + e->rule);
  const std::uint32_t seed = options.seed ? options.seed : world.world.seed;
  double duration = options.duration_s;
  for (int k = options.first_robot; k < options.first_robot + options.robots; ++k) {
    std::vector<Eigen::Vector2d> route = world.world.route_m;
    if (k % 2 == 1) std::reverse(route.begin(), route.end());
    RouteFollower follower(route, options.speed_mps, options.turn_rate_radps);
    const Pose2 start = follower.at(0);
    robots_.push_back({"robot" + std::to_string(k + 1), follower, OdometrySimulator(start, options.odometry), start,
                       std::mt19937(seed * 7919u + static_cast<std::uint32_t>(k))});
    if (options.duration_s == 0) duration = std::max(duration, follower.duration_s());
  }
  steps_ = static_cast<std::size_t>(std::floor(duration * options.lidar.rate_hz)) + 1;
}

std::vector<PersonState> Simulation::people_at(std::size_t i) const {
  return people_.at(static_cast<double>(i) * period_s());
}

std::vector<RobotFrame> Simulation::step(std::size_t i) {
  if (i != next_step_) throw std::logic_error("simulation steps must be taken in order");
  ++next_step_;
  const double t = static_cast<double>(i) * period_s();
  const std::vector<PersonState> people = people_at(i);
  const std::vector<Box> bodies = PeopleSimulator::bodies(people);
  std::vector<RobotFrame> frames;
  for (std::size_t k = 0; k < robots_.size(); ++k) {
    Robot& robot = robots_[k];
    const Pose2 truth = robot.route.at(t);
    const Pose2 odom = i == 0 ? truth : robot.odometry.step(robot.last_true, truth, robot.rng);
    robot.last_true = truth;
    RobotFrame frame;
    frame.robot = static_cast<int>(k) + options_.first_robot;
    frame.robot_id = robot.id;
    frame.seq = i;
    frame.stamp_ns = stamp_ns(i, period_s());
    frame.T_map_sensor = to_isometry(truth, options_.lidar.mount_height_m);
    frame.T_odom_sensor = to_isometry(odom, options_.lidar.mount_height_m);
    frame.scan = simulate_scan(raycaster_, frame.T_map_sensor, options_.lidar, bodies, robot.rng);
    frame.scan.stamp_ns = frame.stamp_ns;
    frame.scan.seq = i;
    frame.place = place_label(world_, {truth.x_m, truth.y_m});
    frame.detections = detect_people(people, raycaster_, frame.T_map_sensor.translation(), options_.detector, robot.rng);
    frames.push_back(std::move(frame));
  }
  return frames;
}

}  // namespace semmap::sim
