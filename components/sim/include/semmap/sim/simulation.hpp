#pragma once
// A run of the simulator: robots driving the world's route with their lidars, walkers on the
// flows, detections. Step i is the time i / rate_hz for every robot. Seeded and deterministic:
// the same world, options and seed give the same frames, bit for bit.

#include <memory>
#include <random>
#include <string>
#include <vector>

#include "semmap/core/point_cloud.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/lidar.hpp"
#include "semmap/sim/people.hpp"
#include "semmap/sim/places.hpp"
#include "semmap/sim/raycaster.hpp"
#include "semmap/sim/route.hpp"

namespace semmap::sim {

struct SimulationOptions {
  LidarOptions lidar;
  OdometryOptions odometry;
  DetectorOptions detector;
  double speed_mps = 1.0;         // robots' driving speed
  double turn_rate_radps = 0.6;   // turning in place at route corners
  int robots = 1;                 // robot k drives the route forwards (even k) or backwards (odd k)
  int first_robot = 0;            // simulate robots first_robot .. first_robot + robots - 1 (a sim component runs one)
  double duration_s = 0.0;        // 0: until the route ends
  std::uint32_t seed = 0;         // 0: the world's seed
  bool people = true;

  std::optional<OptionError> Validate() const;
};

struct RobotFrame {
  int robot = 0;
  std::string robot_id;              // "robot1", "robot2", ...
  std::uint64_t seq = 0;
  std::int64_t stamp_ns = 0;
  PointCloud scan;                   // sensor frame; intensity = SurfaceLabel of each hit
  Eigen::Isometry3d T_map_sensor = Eigen::Isometry3d::Identity();   // ground truth
  Eigen::Isometry3d T_odom_sensor = Eigen::Isometry3d::Identity();  // wheel odometry (drifts)
  PlaceLabel place;
  std::vector<Detection> detections;
};

class Simulation {
 public:
  Simulation(const BuiltWorld& world, const SimulationOptions& options);

  std::size_t step_count() const { return steps_; }
  double period_s() const { return 1.0 / options_.lidar.rate_hz; }
  // Frames of step i, one per robot. Steps must be taken in order (odometry integrates).
  std::vector<RobotFrame> step(std::size_t i);
  std::vector<PersonState> people_at(std::size_t i) const;
  const BuiltWorld& world() const { return world_; }
  const Raycaster& raycaster() const { return raycaster_; }
  static std::int64_t stamp_ns(std::size_t i, double period_s);

 private:
  struct Robot {
    std::string id;
    RouteFollower route;
    OdometrySimulator odometry;
    Pose2 last_true;
    std::mt19937 rng;
  };
  const BuiltWorld& world_;
  SimulationOptions options_;
  Raycaster raycaster_;
  PeopleSimulator people_;
  std::vector<Robot> robots_;
  std::size_t steps_ = 0;
  std::size_t next_step_ = 0;
};

}  // namespace semmap::sim
