#include <gtest/gtest.h>

#include <cmath>

#include "semmap/pose_graph/keyframe_graph.hpp"

namespace semmap::pose_graph {
namespace {

Keyframe keyframe_at(std::uint64_t id, double x_m) {
  Keyframe k;
  k.id = id;
  k.stamp_ns = static_cast<std::int64_t>(id) * 1'000'000'000;
  k.T_odom_sensor.translation() = Eigen::Vector3d(x_m, 0, 0);
  k.covariance_from_previous = Covariance6::Identity() * 1e-4;
  for (int i = 0; i < 50; ++i) k.cloud.points.emplace_back(static_cast<float>(i) * 0.1f, 1.f, 0.f);
  return k;
}

TEST(KeyframeGraph, ChainsKeyframesBridgesAGapAndRejectsIdsThatDoNotIncrease) {
  KeyframeGraphOptions options;
  options.loop_closure.enabled = false;
  KeyframeGraph graph(options);
  graph.add(keyframe_at(0, 0.0));
  graph.add(keyframe_at(1, 1.0));
  graph.add(keyframe_at(3, 3.2));  // keyframe 2 never arrived
  ASSERT_EQ(graph.nodes().size(), 3u);
  ASSERT_EQ(graph.edges().size(), 2u);
  EXPECT_EQ(graph.edges()[1].from, 1u);
  EXPECT_EQ(graph.edges()[1].to, 2u);
  EXPECT_NEAR(graph.edges()[1].T_from_to.translation().x(), 2.2, 1e-12);
  EXPECT_NEAR(graph.nodes()[2].T_map_sensor.translation().x(), 3.2, 1e-12);
  EXPECT_THROW(graph.add(keyframe_at(3, 4.0)), std::invalid_argument);
  const PoseGraph g2o = graph.to_pose_graph();
  EXPECT_EQ(g2o.vertices.size(), 3u);
  EXPECT_TRUE(g2o.vertices[0].fixed);
  EXPECT_EQ(g2o.edges[0].information.rows(), 6);
  // Odometry frame = map frame until a loop closure moves something.
  EXPECT_TRUE(graph.T_map_odom().isApprox(Eigen::Isometry3d::Identity()));
  EXPECT_EQ(graph.map_cloud(0.0).size(), 150u);
}

TEST(KeyframeGraph, InformationOfAQuaternionEdgeIsFourTimesTheRotationVectors) {
  Covariance6 c = Covariance6::Identity() * 0.01;
  const Eigen::MatrixXd se3 = information_from_covariance(PoseGraph::Kind::kSE3, c);
  EXPECT_NEAR(se3(0, 0), 100.0, 1e-9);
  EXPECT_NEAR(se3(3, 3), 400.0, 1e-9);  // q_v = theta / 2
  const Eigen::MatrixXd se2 = information_from_covariance(PoseGraph::Kind::kSE2, c);
  ASSERT_EQ(se2.rows(), 3);
  EXPECT_NEAR(se2(2, 2), 100.0, 1e-9);  // yaw, no quaternion factor in 2D
}

// A 12 x 8 m room with a few boxes, seen by a 360-beam laser (8 m range) from keyframes every 0.5 m
// along a rectangle driven once and a third again, with odometry that drifts (1 % long, 0.3 deg per
// keyframe): 61 keyframes, revisits from keyframe ~48 on.
struct Segment {
  Eigen::Vector2d a, b;
};

std::vector<Segment> room() {
  std::vector<Segment> walls;
  const auto box = [&](double x0, double y0, double x1, double y1) {
    walls.push_back({{x0, y0}, {x1, y0}});
    walls.push_back({{x1, y0}, {x1, y1}});
    walls.push_back({{x1, y1}, {x0, y1}});
    walls.push_back({{x0, y1}, {x0, y0}});
  };
  box(0, 0, 12, 8);
  box(3.5, 3.6, 4.5, 4.2);
  box(7.8, 3.0, 8.3, 4.5);
  box(5.6, 0.0, 5.9, 0.8);
  box(11.2, 5.0, 12.0, 5.3);
  box(1.0, 7.4, 2.2, 8.0);
  walls.push_back({{6.0, 5.2}, {7.2, 5.9}});
  return walls;
}

PointCloud scan_from(const Eigen::Isometry3d& T_world_sensor, const std::vector<Segment>& walls) {
  PointCloud cloud;
  const Eigen::Vector2d origin = T_world_sensor.translation().head<2>();
  const double yaw = std::atan2(T_world_sensor.linear()(1, 0), T_world_sensor.linear()(0, 0));
  for (int beam = 0; beam < 360; ++beam) {
    const double angle = beam * M_PI / 180.0;
    const Eigen::Vector2d d(std::cos(yaw + angle), std::sin(yaw + angle));
    double range = 8.0;
    for (const Segment& w : walls) {
      const Eigen::Vector2d e = w.b - w.a;
      const double denominator = d.x() * e.y() - d.y() * e.x();
      if (std::abs(denominator) < 1e-12) continue;
      const Eigen::Vector2d q = w.a - origin;
      const double t = (q.x() * e.y() - q.y() * e.x()) / denominator;
      const double u = (q.x() * d.y() - q.y() * d.x()) / denominator;
      if (t > 0.05 && u >= 0 && u <= 1) range = std::min(range, t);
    }
    if (range < 8.0) cloud.points.emplace_back(static_cast<float>(range * std::cos(angle)), static_cast<float>(range * std::sin(angle)), 0.f);
  }
  return cloud;
}

Eigen::Isometry3d planar_pose(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, 0);
  return T;
}

std::vector<Eigen::Isometry3d> rectangle_route() {
  const Eigen::Vector2d corners[4] = {{2, 2}, {10, 2}, {10, 6}, {2, 6}};
  std::vector<Eigen::Isometry3d> route;
  for (int lap_side = 0; lap_side < 5; ++lap_side) {
    const Eigen::Vector2d a = corners[lap_side % 4], b = corners[(lap_side + 1) % 4];
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    const int steps = static_cast<int>(std::round((b - a).norm() / 0.5));
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
      route.push_back(planar_pose(p.x(), p.y(), yaw));
    }
  }
  route.resize(61);  // ends part way along the second lap's first side
  return route;
}

KeyframeGraphOptions laser_options() {
  // As the mapper's planar_laser_defaults(): SE(2), cells of 3 points, 3 m search and correction.
  KeyframeGraphOptions o;
  o.planar = true;
  o.loop_closure.registration.planar = true;
  o.loop_closure.registration.min_points_per_cell = 3;
  o.loop_closure.overlap_voxel_m = 0.2;
  o.loop_closure.min_keyframe_separation = 30;
  o.loop_closure.search_radius_m = 3.0;
  o.loop_closure.max_correction_m = 3.0;
  return o;
}

struct RoomRun {
  KeyframeGraphUpdate last;
  std::vector<Eigen::Isometry3d> truth;
  double max_error_m = 0.0;   // keyframe estimates against truth
  double twin_error_m = 0.0;  // of the twin keyframe
};

// Feeds the room's keyframes; keyframe `twin` (if >= 0) sees the room from 1.2 m further along x, as
// a registration that slid by a bay along a corridor would: its loop candidates are wrong by 1.2 m.
RoomRun run_room(KeyframeGraph& graph, int twin) {
  RoomRun run;
  run.truth = rectangle_route();
  const auto walls = room();
  Eigen::Isometry3d T_odom = run.truth[0];
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    if (k > 0) {
      Eigen::Isometry3d step = run.truth[k - 1].inverse() * run.truth[k];
      step.translation() *= 1.01;
      T_odom = T_odom * step * planar_pose(0, 0, 0.3 * M_PI / 180.0);
    }
    Keyframe keyframe;
    keyframe.id = k;
    keyframe.T_odom_sensor = T_odom;
    keyframe.covariance_from_previous = Covariance6::Identity() * 1e-4;
    const Eigen::Isometry3d seen_from = static_cast<int>(k) == twin ? planar_pose(1.2, 0, 0) * run.truth[k] : run.truth[k];
    keyframe.cloud = scan_from(seen_from, walls);
    run.last = graph.add(std::move(keyframe));
  }
  // Errors after aligning the first keyframe (the map frame is its odometry pose).
  const Eigen::Isometry3d align = run.truth[0] * graph.nodes()[0].T_map_sensor.inverse();
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    const double e = ((align * graph.nodes()[k].T_map_sensor).translation() - run.truth[k].translation()).norm();
    run.max_error_m = std::max(run.max_error_m, e);
    if (static_cast<int>(k) == twin) run.twin_error_m = e;
  }
  return run;
}

std::size_t loops_at(const KeyframeGraph& graph, std::size_t new_node) {
  std::size_t n = 0;
  for (const auto& e : graph.edges()) n += e.loop_closure && e.to == new_node;
  return n;
}

TEST(KeyframeGraph, RightLoopsInARoomAreAcceptedAndKeepTheirFullWeight) {
  KeyframeGraphOptions options = laser_options();
  options.loop_closure.enabled = false;
  KeyframeGraph odometry_only(options);
  const double drift_m = run_room(odometry_only, -1).max_error_m;

  KeyframeGraph graph(laser_options());
  const RoomRun run = run_room(graph, -1);
  const LoopClosureCounts& c = graph.loop_closure_counts();
  std::printf("odometry only %.3f m, loop closure %.3f m; %s\n", drift_m, run.max_error_m, c.summary().c_str());
  EXPECT_GT(drift_m, 0.5);  // the drift loop closure has to undo
  EXPECT_LT(run.max_error_m, 0.15);
  EXPECT_GE(c.accepted, 10u);
  EXPECT_EQ(c.disabled_by_optimizer, 0u);
  EXPECT_EQ(c.accepted, graph.loop_closures());
  EXPECT_EQ(c.candidates, c.accepted + c.rejected_by_check() + c.pending);
  for (const auto& e : graph.edges()) {
    if (e.loop_closure) {
      EXPECT_GT(e.scale, 0.5) << e.from << " -> " << e.to << " chi2 " << e.chi2;
    }
  }
  EXPECT_EQ(run.last.counts.accepted, c.accepted);
}

TEST(KeyframeGraph, AWrongLoopWithoutAConsistentPartnerIsRejectedByTheCheck) {
  constexpr int twin = 52;
  KeyframeGraphOptions options = laser_options();
  options.loop_closure.verify_consistency = true;
  KeyframeGraph graph(options);
  const RoomRun run = run_room(graph, twin);
  const LoopClosureCounts& c = graph.loop_closure_counts();
  std::printf("loop closure %.3f m; %s\n", run.max_error_m, c.summary().c_str());
  EXPECT_EQ(loops_at(graph, twin), 0u);
  EXPECT_GE(c.rejected_inconsistent, 1u);
  EXPECT_GE(c.accepted, 10u);
  EXPECT_LT(run.max_error_m, 0.15);
}

TEST(KeyframeGraph, AWrongLoopThatPassesEveryCheckIsDisabledByTheOptimiser) {
  constexpr int twin = 52;
  KeyframeGraphOptions options = laser_options();  // verify_consistency off, as by default
  KeyframeGraph graph(options);
  const RoomRun run = run_room(graph, twin);
  const LoopClosureCounts& c = graph.loop_closure_counts();
  std::printf("loop closure %.3f m (twin %.3f m); %s\n", run.max_error_m, run.twin_error_m, c.summary().c_str());
  ASSERT_GE(loops_at(graph, twin), 1u);  // the wrong loop entered the graph
  for (const auto& e : graph.edges()) {
    if (!e.loop_closure) continue;
    if (e.to == static_cast<std::size_t>(twin)) {
      EXPECT_LT(e.scale, options.loop_closure.dcs_disabled_scale) << "chi2 " << e.chi2;
    } else {
      EXPECT_GT(e.scale, 0.5) << e.from << " -> " << e.to << " chi2 " << e.chi2;
    }
  }
  EXPECT_EQ(c.disabled_by_optimizer, loops_at(graph, twin));
  EXPECT_LT(run.max_error_m, 0.15);
  // The disabled edge stays in the g2o graph with its scaled information.
  const PoseGraph g2o = graph.to_pose_graph();
  EXPECT_EQ(g2o.edges.size(), graph.edges().size());

  // With Huber instead of the scales, the same wrong loop bends the map (what DCS is for).
  options.loop_closure.dcs = false;
  KeyframeGraph huber(options);
  const RoomRun bent = run_room(huber, twin);
  std::printf("Huber only: %.3f m (twin %.3f m)\n", bent.max_error_m, bent.twin_error_m);
  EXPECT_GT(bent.twin_error_m, run.twin_error_m);
}

TEST(KeyframeGraph, LoopOptionsAreValidated) {
  KeyframeGraphOptions o;
  o.loop_closure.consistency_window = 0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "loop_closure.consistency_window");
  o = {};
  o.loop_closure.dcs_phi = 0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "loop_closure.dcs_phi");
  EXPECT_THROW(KeyframeGraph{o}, std::invalid_argument);
}

}  // namespace
}  // namespace semmap::pose_graph
