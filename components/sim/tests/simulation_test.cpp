#include <gtest/gtest.h>

#include "semmap/core/config.hpp"
#include "semmap/sim/route.hpp"
#include "semmap/sim/simulation.hpp"

namespace semmap::sim {
namespace {

BuiltWorld small_world() {
  return build_world(read_world(config::Node::from_string(
      "name: t\nseed: 3\nhalls: [{name: h, min_m: [0, 0], max_m: [30, 20]}]\n"
      "racks: [{name: R, origin_m: [5, 10], bays: 4, kind: double}]\n"
      "route_m: [2, 7, 20, 7, 20, 13, 2, 13]\n"
      "people: {count: 3, flows: [{path_m: [1, 2, 28, 2]}]}\n", "t.yaml")));
}

TEST(Route, DrivesStraightAndTurnsInPlace) {
  RouteFollower route({{0, 0}, {10, 0}, {10, 5}}, 1.0, 0.5);
  EXPECT_NEAR(route.at(5).x_m, 5.0, 1e-9);
  EXPECT_NEAR(route.at(10).x_m, 10.0, 1e-9);
  // The corner: a quarter turn at 0.5 rad/s takes pi seconds, in place.
  const Pose2 mid_turn = route.at(10 + M_PI / 2 / 0.5 / 2);
  EXPECT_NEAR(mid_turn.x_m, 10.0, 1e-9);
  EXPECT_NEAR(mid_turn.yaw_rad, M_PI / 4, 1e-9);
  EXPECT_NEAR(route.duration_s(), 10 + M_PI + 5, 1e-9);
  EXPECT_NEAR(route.at(1000).y_m, 5.0, 1e-9);
}

TEST(Simulation, IsDeterministicForASeed) {
  const BuiltWorld world = small_world();
  SimulationOptions options;
  options.duration_s = 0.3;
  options.lidar.azimuth_step_deg = 1.0;
  Simulation a(world, options), b(world, options);
  ASSERT_EQ(a.step_count(), 4u);
  for (std::size_t i = 0; i < a.step_count(); ++i) {
    const auto fa = a.step(i), fb = b.step(i);
    ASSERT_EQ(fa.size(), 1u);
    EXPECT_EQ(fa[0].scan.points, fb[0].scan.points);
    EXPECT_EQ(fa[0].scan.intensity, fb[0].scan.intensity);
    EXPECT_TRUE(fa[0].T_odom_sensor.isApprox(fb[0].T_odom_sensor));
  }
}

TEST(Simulation, ScansSeeTheRackAndOdometryDrifts) {
  const BuiltWorld world = small_world();
  SimulationOptions options;
  options.lidar.azimuth_step_deg = 1.0;
  options.lidar.range_noise_m = 0.0;
  options.lidar.dropout_probability = 0.0;
  options.robots = 2;
  Simulation sim(world, options);
  std::size_t pole_hits = 0;
  std::vector<RobotFrame> last;
  for (std::size_t i = 0; i < sim.step_count(); ++i) {
    last = sim.step(i);
    ASSERT_EQ(last.size(), 2u);
    for (float label : last[0].scan.intensity) pole_hits += label == static_cast<float>(SurfaceLabel::kRackPole);
    if (i == 50) {  // x = 7 m, beside the rack's right face
      EXPECT_EQ(last[0].place.aisle, "in_aisle");
      // Exact ray casts: every point lies on a surface; the floor points are at z = 0 in the map.
      for (std::size_t p = 0; p < last[0].scan.size(); ++p) {
        if (last[0].scan.intensity[p] != static_cast<float>(SurfaceLabel::kFloor)) continue;
        const Eigen::Vector3d q = last[0].T_map_sensor * last[0].scan.points[p].cast<double>();
        ASSERT_NEAR(q.z(), 0.0, 1e-4);
      }
    }
  }
  EXPECT_GT(pole_hits, 1000u);
  EXPECT_EQ(last[0].robot_id, "robot1");
  EXPECT_EQ(last[1].robot_id, "robot2");
  // Robot 2 drives the route backwards: it ends where robot 1 started.
  // (within one scan period of driving: the last step falls at most 0.1 s before the route ends)
  EXPECT_NEAR(last[1].T_map_sensor.translation().x(), 2.0, 0.11);
  EXPECT_NEAR(last[1].T_map_sensor.translation().y(), 7.0, 0.11);
  // Wheel odometry drifts away from the truth over the route, but not wildly.
  const double drift = (last[0].T_odom_sensor.translation() - last[0].T_map_sensor.translation()).norm();
  EXPECT_GT(drift, 1e-3);
  EXPECT_LT(drift, 3.0);
}

}  // namespace
}  // namespace semmap::sim
