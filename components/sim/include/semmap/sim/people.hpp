#pragma once
// Walkers on the world's flows (busier flows get more walkers), seen by the lidar as moving boxes,
// and what a people detector on a robot would report: misses, position noise, false positives.

#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"
#include "semmap/sim/box.hpp"
#include "semmap/sim/raycaster.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::sim {

struct PersonState {
  int id = 0;
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();
  Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
};

struct DetectorOptions {
  double range_m = 15.0;              // people farther away are not detected
  double miss_probability = 0.1;
  double position_noise_m = 0.1;      // standard deviation per axis
  double false_positives_per_scan = 0.05;  // mean of a Poisson count

  std::optional<OptionError> Validate() const;
};

struct Detection {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // map frame
  bool true_positive = true;
  int person_id = -1;   // -1 for a false positive
};

class PeopleSimulator {
 public:
  PeopleSimulator(const PeopleOptions& options, std::uint32_t seed);
  std::vector<PersonState> at(double t_s) const;
  // Each walker as a box (0.5 x 0.35 x 1.75 m), facing its direction of motion.
  static std::vector<Box> bodies(const std::vector<PersonState>& people);

 private:
  struct Walker {
    int id;
    const PeopleFlow* flow;
    double offset_m;   // where on the flow's there-and-back loop it starts
    double speed_mps;
  };
  std::vector<Walker> walkers_;
  std::vector<double> flow_lengths_m_;
  PeopleOptions options_;
};

// Detections by a sensor at `sensor_m`: people in range and in line of sight (the ray to their
// chest reaches them before any static box), each missed with a probability, with noise; plus
// false positives on points of clutter near the sensor.
std::vector<Detection> detect_people(const std::vector<PersonState>& people, const Raycaster& raycaster,
                                     const Eigen::Vector3d& sensor_m, const DetectorOptions& options, std::mt19937& rng);

}  // namespace semmap::sim
