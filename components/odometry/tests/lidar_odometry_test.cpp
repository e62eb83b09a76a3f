#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "semmap/odometry/lidar_odometry.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"
#include "semmap/sim/ground_truth.hpp"

namespace semmap::odometry {
namespace {

sim::BuiltWorld coop_world() {
  return sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml"));
}

TEST(LidarOdometryOptions, ValidateNamesTheField) {
  LidarOdometryOptions o;
  EXPECT_FALSE(o.Validate());
  o.keyframe_translation_m = 0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "keyframe_translation_m");
  o = {};
  o.registration.resolutions_m.clear();
  EXPECT_EQ(o.Validate()->field, "registration.resolutions_m");
  EXPECT_THROW(LidarOdometry{o}, std::invalid_argument);
  o = {};
  o.coarse_level_without_wheel_m = -1.0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "coarse_level_without_wheel_m");
}

// The coarse level is for scans predicted by constant velocity: with wheel odometry every scan
// registers exactly as without the level; without, the level runs (more iterations).
TEST(LidarOdometry, TheCoarseLevelRunsOnlyWithoutWheelOdometry) {
  const sim::BuiltWorld world = coop_world();
  sim::SimulationOptions sim_options;
  sim_options.duration_s = 3.0;
  sim_options.lidar.azimuth_step_deg = 0.8;
  sim::Simulation simulation(world, sim_options);
  LidarOdometryOptions without_level;
  without_level.coarse_level_without_wheel_m = 0.0;
  LidarOdometry wheel_with(LidarOdometryOptions{}), wheel_without(without_level);
  LidarOdometry cv_with(LidarOdometryOptions{}), cv_without(without_level);
  int cv_iterations_with = 0, cv_iterations_without = 0;
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    const sim::RobotFrame frame = simulation.step(i).front();
    const OdometryStep a = wheel_with.process(frame.scan, frame.T_odom_sensor);
    const OdometryStep b = wheel_without.process(frame.scan, frame.T_odom_sensor);
    EXPECT_TRUE(a.T_odom_sensor.isApprox(b.T_odom_sensor, 1e-12)) << "scan " << i;
    EXPECT_EQ(a.iterations, b.iterations) << "scan " << i;
    cv_iterations_with += cv_with.process(frame.scan).iterations;
    cv_iterations_without += cv_without.process(frame.scan).iterations;
  }
  EXPECT_GT(cv_iterations_with, cv_iterations_without);
}

// 12 s of the simulated Coop-like warehouse (VLP-16-like lidar, 10 Hz, 1 m/s, people walking):
// the lidar odometry must follow the true motion closely (measured: 4 cm). The bound, 1% of the distance driven
// plus 5 cm, is well inside what keyframe-based NDT odometry achieves on structured scenes.
TEST(LidarOdometry, FollowsTheSimulatedWarehouseRoute) {
  const sim::BuiltWorld world = coop_world();
  sim::SimulationOptions sim_options;
  sim_options.duration_s = 12.0;
  sim_options.lidar.azimuth_step_deg = 0.4;  // half the points: keeps the test quick
  sim::Simulation simulation(world, sim_options);

  LidarOdometry odometry(LidarOdometryOptions{});
  Eigen::Isometry3d T_map_odom = Eigen::Isometry3d::Identity();
  double path_m = 0.0, max_error_m = 0.0;
  Eigen::Vector3d last_true = Eigen::Vector3d::Zero();
  std::size_t keyframes = 0;
  Eigen::Isometry3d T_odom_last_keyframe = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    const sim::RobotFrame frame = simulation.step(i).front();
    const OdometryStep step = odometry.process(frame.scan, frame.T_odom_sensor);
    if (i == 0) {
      T_map_odom = frame.T_map_sensor;  // the odometry frame is the first sensor pose
      last_true = frame.T_map_sensor.translation();
      ASSERT_TRUE(step.keyframe.has_value());
      EXPECT_EQ(step.keyframe->id, 0u);
    } else {
      EXPECT_TRUE(step.registered) << "scan " << i << ": " << step.message;
      path_m += (frame.T_map_sensor.translation() - last_true).norm();
      last_true = frame.T_map_sensor.translation();
    }
    const Eigen::Vector3d estimate = (T_map_odom * step.T_odom_sensor).translation();
    max_error_m = std::max(max_error_m, (estimate - frame.T_map_sensor.translation()).norm());
    if (step.keyframe) {
      ++keyframes;
      EXPECT_EQ(step.keyframe->id + 1, keyframes);
      EXPECT_FALSE(step.keyframe->cloud.empty());
      if (step.keyframe->id > 0) {
        const Eigen::Isometry3d delta = T_odom_last_keyframe.inverse() * step.keyframe->T_odom_sensor;
        EXPECT_TRUE(delta.translation().norm() > 1.0 || Eigen::AngleAxisd(delta.linear()).angle() > 0.2618);
        const Eigen::LLT<Covariance6> llt(step.keyframe->covariance_from_previous);
        EXPECT_EQ(llt.info(), Eigen::Success) << "keyframe edge covariance must be positive definite";
      }
      T_odom_last_keyframe = step.keyframe->T_odom_sensor;
    }
  }
  std::printf("path %.2f m, max position error %.3f m, %zu keyframes\n", path_m, max_error_m, keyframes);
  ASSERT_GT(path_m, 8.0);
  EXPECT_LT(max_error_m, 0.01 * path_m + 0.05) << "path " << path_m << " m";
  // Keyframes about every metre driven (plus the turns).
  EXPECT_GE(keyframes, static_cast<std::size_t>(path_m / 1.2));
}

TEST(LidarOdometry, EmptyAndNaNScansDoNotMoveOrCrash) {
  LidarOdometry odometry(LidarOdometryOptions{});
  PointCloud empty;
  OdometryStep step = odometry.process(empty);
  EXPECT_FALSE(step.keyframe.has_value());
  EXPECT_NE(step.message.find("no points"), std::string::npos);
  PointCloud nan_cloud;
  nan_cloud.points.assign(100, Eigen::Vector3f::Constant(NAN));
  step = odometry.process(nan_cloud);
  EXPECT_FALSE(step.keyframe.has_value());
  EXPECT_EQ(odometry.keyframe_count(), 0u);
}

}  // namespace
}  // namespace semmap::odometry
