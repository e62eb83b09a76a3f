#include <gtest/gtest.h>

#include <array>
#include <cmath>

#include "semmap/pose_graph/keyframe_graph.hpp"
#include "semmap/pose_graph/keyframe_graph_params.hpp"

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

PointCloud scan_from(const Eigen::Isometry3d& T_world_sensor, const std::vector<Segment>& walls, double max_range_m = 8.0) {
  PointCloud cloud;
  const Eigen::Vector2d origin = T_world_sensor.translation().head<2>();
  const double yaw = std::atan2(T_world_sensor.linear()(1, 0), T_world_sensor.linear()(0, 0));
  for (int beam = 0; beam < 360; ++beam) {
    const double angle = beam * M_PI / 180.0;
    const Eigen::Vector2d d(std::cos(yaw + angle), std::sin(yaw + angle));
    double range = max_range_m;
    for (const Segment& w : walls) {
      const Eigen::Vector2d e = w.b - w.a;
      const double denominator = d.x() * e.y() - d.y() * e.x();
      if (std::abs(denominator) < 1e-12) continue;
      const Eigen::Vector2d q = w.a - origin;
      const double t = (q.x() * e.y() - q.y() * e.x()) / denominator;
      const double u = (q.x() * d.y() - q.y() * d.x()) / denominator;
      if (t > 0.05 && u >= 0 && u <= 1) range = std::min(range, t);
    }
    if (range < max_range_m) cloud.points.emplace_back(static_cast<float>(range * std::cos(angle)), static_cast<float>(range * std::sin(angle)), 0.f);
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

// A corridor 2 m wide around a 20 x 12 m block, with boxes along its walls so that places differ,
// driven once round and 11 m again, keyframes every metre. The odometry turns 25 deg too far at
// keyframe 11: back at the start the estimate is ~4 m and 25 deg off the keyframes of the first
// metres, beyond the local search (3 m, 20 deg).
std::vector<Segment> corridor_loop() {
  std::vector<Segment> walls;
  const auto box = [&](double x0, double y0, double w, double h) {
    const double x1 = x0 + w, y1 = y0 + h;
    walls.push_back({{x0, y0}, {x1, y0}});
    walls.push_back({{x1, y0}, {x1, y1}});
    walls.push_back({{x1, y1}, {x0, y1}});
    walls.push_back({{x0, y1}, {x0, y0}});
  };
  box(0, 0, 24, 16);  // outer wall
  box(2, 2, 20, 12);  // the block the corridor goes round
  for (const auto& [x, y, w, h] : std::vector<std::array<double, 4>>{
           {4, 0, 0.6, 0.4}, {9.5, 1.6, 0.8, 0.4}, {15, 0, 0.3, 0.7}, {19.2, 1.7, 0.5, 0.3}, {23.5, 4, 0.5, 0.8},
           {22, 8.2, 0.4, 0.5}, {23.4, 11.5, 0.6, 0.3}, {18, 15.5, 1.0, 0.5}, {13, 14, 0.5, 0.4}, {7.5, 15.6, 0.4, 0.4},
           {4, 14, 0.8, 0.3}, {0, 11, 0.5, 0.6}, {1.6, 7, 0.4, 0.9}, {0, 3.5, 0.3, 0.4}, {6.5, 0, 0.4, 0.3}}) {
    box(x, y, w, h);
  }
  return walls;
}

std::vector<Eigen::Isometry3d> corridor_route() {
  const Eigen::Vector2d corners[5] = {{1, 1}, {23, 1}, {23, 15}, {1, 15}, {1, 1}};
  std::vector<Eigen::Isometry3d> route;
  for (int side = 0; side < 5; ++side) {
    const Eigen::Vector2d a = corners[side % 4], b = corners[(side + 1) % 4];
    const double yaw = std::atan2(b.y() - a.y(), b.x() - a.x());
    const int steps = static_cast<int>(std::round((b - a).norm()));
    for (int s = 0; s < steps; ++s) {
      const Eigen::Vector2d p = a + (b - a) * (static_cast<double>(s) / steps);
      route.push_back(planar_pose(p.x(), p.y(), yaw));
    }
  }
  route.resize(83);  // the lap (72 keyframes) and 11 m of the first side again
  return route;
}

struct CorridorRun {
  std::vector<Eigen::Isometry3d> truth;
  // The revisit's keyframes relative to the first side's (k - 72 -> k), against the truth: how
  // well the loop is closed.
  double revisit_error_m = 0.0, revisit_error_deg = 0.0;
};

// `wrong_turn_rad` is added to the odometry step into keyframe 11.
CorridorRun run_corridor(KeyframeGraph& graph, double wrong_turn_rad) {
  CorridorRun run;
  run.truth = corridor_route();
  const auto walls = corridor_loop();
  Eigen::Isometry3d T_odom = run.truth[0];
  for (std::size_t k = 0; k < run.truth.size(); ++k) {
    if (k > 0) T_odom = T_odom * run.truth[k - 1].inverse() * run.truth[k] * planar_pose(0, 0, k == 11 ? wrong_turn_rad : 0.0);
    Keyframe keyframe;
    keyframe.id = k;
    keyframe.T_odom_sensor = T_odom;
    keyframe.covariance_from_previous = Covariance6::Identity() * 1e-4;
    keyframe.cloud = scan_from(run.truth[k], walls);
    graph.add(std::move(keyframe));
  }
  for (std::size_t k = 73; k < run.truth.size(); ++k) {
    const auto& nodes = graph.nodes();
    const Eigen::Isometry3d estimate = nodes[k - 72].T_map_sensor.inverse() * nodes[k].T_map_sensor;
    const Eigen::Isometry3d e = (run.truth[k - 72].inverse() * run.truth[k]).inverse() * estimate;
    run.revisit_error_m = std::max(run.revisit_error_m, e.translation().norm());
    run.revisit_error_deg = std::max(run.revisit_error_deg, Eigen::AngleAxisd(e.linear()).angle() * 180 / M_PI);
  }
  return run;
}

TEST(KeyframeGraph, TheGlobalSearchClosesALoopAfterAWrongTurnOfTheOdometry) {
  KeyframeGraphOptions options = laser_options();
  options.loop_closure.global_search = false;
  KeyframeGraph local_only(options);
  const CorridorRun before = run_corridor(local_only, 25.0 * M_PI / 180.0);
  std::printf("local search only: revisit %.2f m %.1f deg off; %s\n", before.revisit_error_m, before.revisit_error_deg,
              local_only.loop_closure_counts().summary().c_str());
  EXPECT_GT(before.revisit_error_m, 3.0);  // the drift the global search has to undo
  EXPECT_GT(before.revisit_error_deg, 20.0);
  EXPECT_EQ(local_only.loop_closure_counts().global.candidates, 0u);

  KeyframeGraph graph(laser_options());
  const CorridorRun after = run_corridor(graph, 25.0 * M_PI / 180.0);
  const LoopClosureCounts& c = graph.loop_closure_counts();
  std::printf("with the global search: revisit %.2f m %.1f deg off; %s\n", after.revisit_error_m, after.revisit_error_deg,
              c.summary().c_str());
  EXPECT_LT(after.revisit_error_m, 0.3);
  EXPECT_LT(after.revisit_error_deg, 2.0);
  EXPECT_GE(c.global.accepted, 2u);  // a loop and its consistent partner at least
  EXPECT_EQ(c.global.disabled_by_optimizer, 0u);  // full weight on entry: the large correction stays applied
  EXPECT_EQ(c.candidates, c.accepted + c.rejected_by_check() + c.pending);
  std::size_t global_loops = 0;
  for (const auto& e : graph.edges()) {
    if (!e.loop_closure || !e.global_search) continue;
    ++global_loops;
    // Right loops: the old keyframe is where the truth says, relative to the new one.
    const Eigen::Isometry3d truth = after.truth[e.from].inverse() * after.truth[e.to];
    EXPECT_LT((truth.inverse() * e.T_from_to).translation().norm(), 0.2) << e.from << " -> " << e.to;
  }
  EXPECT_EQ(global_loops, c.global.accepted);
}

// A straight corridor whose doors repeat every 3 m, seen by a laser of 2.5 m range: each scan sees
// one period, so a place and its twin 3 m along look the same. Driven east from x = 0 to 20 m,
// turned round, and back west to x = 4 m, keyframes every 0.5 m. On the way back the odometry
// takes one step of 3.75 m for 0.5 m (a corridor longer than the laser's range), so from x = 14 m
// on its estimate sits 3.25 m west of the truth, 0.25 m from a twin of the truth.
std::vector<Segment> twin_corridor() {
  std::vector<Segment> walls = {{{-2, -1}, {-2, 1}}, {{26, -1}, {26, 1}}};
  double x = -2;
  for (int k = 0; k <= 9; ++k) {
    const double door = 3.0 * k;  // a door 0.8 m wide on the north side, one 0.5 m wide 1.5 m on to the south
    walls.push_back({{x, 1}, {door, 1}});
    walls.push_back({{door, 1}, {door, 1.5}});
    walls.push_back({{door, 1.5}, {door + 0.8, 1.5}});
    walls.push_back({{door + 0.8, 1.5}, {door + 0.8, 1}});
    x = door + 0.8;
  }
  walls.push_back({{x, 1}, {26, 1}});
  x = -2;
  for (int k = 0; k <= 9; ++k) {
    const double door = 3.0 * k + 1.5;
    walls.push_back({{x, -1}, {door, -1}});
    walls.push_back({{door, -1}, {door, -1.5}});
    walls.push_back({{door, -1.5}, {door + 0.5, -1.5}});
    walls.push_back({{door + 0.5, -1.5}, {door + 0.5, -1}});
    x = door + 0.5;
  }
  walls.push_back({{x, -1}, {26, -1}});
  return walls;
}

struct TwinRun {
  std::size_t wrong_loops = 0;  // loop edges more than 1 m off the truth
  std::size_t right_loops = 0;
};

TwinRun run_twin_corridor(KeyframeGraph& graph) {
  std::vector<Eigen::Isometry3d> truth;
  for (int s = 0; s <= 40; ++s) truth.push_back(planar_pose(0.5 * s, 0, 0));
  for (int t = 1; t <= 6; ++t) truth.push_back(planar_pose(20, 0, t * M_PI / 6));  // turning round, 30 deg a keyframe
  for (int s = 1; s <= 32; ++s) truth.push_back(planar_pose(20 - 0.5 * s, 0, M_PI));
  const auto walls = twin_corridor();
  Eigen::Isometry3d T_odom = truth[0];
  for (std::size_t k = 0; k < truth.size(); ++k) {
    if (k > 0) {
      Eigen::Isometry3d step = truth[k - 1].inverse() * truth[k];
      if (std::abs(truth[k].translation().x() - 14.0) < 1e-9 && k > 41) step.translation().x() = 3.75;  // heading west
      T_odom = T_odom * step;
    }
    Keyframe keyframe;
    keyframe.id = k;
    keyframe.T_odom_sensor = T_odom;
    keyframe.covariance_from_previous = Covariance6::Identity() * 1e-4;
    keyframe.cloud = scan_from(truth[k], walls, 2.5);
    graph.add(std::move(keyframe));
  }
  TwinRun run;
  for (const auto& e : graph.edges()) {
    if (!e.loop_closure) continue;
    const double error_m = ((truth[e.from].inverse() * truth[e.to]).inverse() * e.T_from_to).translation().norm();
    (error_m > 1.0 ? run.wrong_loops : run.right_loops)++;
  }
  return run;
}

TEST(KeyframeGraph, AMatchOntoATwinOfTheCorridorIsRejectedAsAmbiguous) {
  KeyframeGraphOptions options = laser_options();
  options.loop_closure.search_radius_m = 0.01;  // no old keyframe this close: the global search alone
  options.loop_closure.drift_fraction = 0.25;   // a reach of ~5 m, so that the window holds both twins
  options.loop_closure.submap_keyframes = 10;   // and the submap too
  KeyframeGraph graph(options);
  const TwinRun run = run_twin_corridor(graph);
  const LoopClosureCounts& c = graph.loop_closure_counts();
  std::printf("twin corridor: %zu wrong, %zu right loops; %s\n", run.wrong_loops, run.right_loops, c.summary().c_str());
  EXPECT_EQ(run.wrong_loops, 0u);
  EXPECT_GE(c.global.rejected_ambiguous, 5u);

  // Without the margin over the best pose elsewhere, the twin's matches enter the graph (in
  // consistent pairs: both slid by the same 3 m).
  options.loop_closure.global_min_margin = 0.0;
  KeyframeGraph unchecked(options);
  const TwinRun aliased = run_twin_corridor(unchecked);
  std::printf("no margin: %zu wrong, %zu right loops; %s\n", aliased.wrong_loops, aliased.right_loops,
              unchecked.loop_closure_counts().summary().c_str());
  EXPECT_GE(aliased.wrong_loops, 2u);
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
  o = {};
  o.loop_closure.drift_fraction = -0.01;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "loop_closure.drift_fraction");
  o = {};
  o.loop_closure.max_drift_reach_m = 45.0;  // with the 7 m radius beyond the correlative window's 50 m
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "loop_closure.max_drift_reach_m");
  o.loop_closure.global_search = false;
  EXPECT_FALSE(o.Validate());
  o = {};
  o.loop_closure.global_correlative.yaw_step_rad = 0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "loop_closure.global_correlative.yaw_step_rad");
}

TEST(KeyframeGraph, GlobalSearchKeysAreReadStrictlyAndAnErrorNamesTheKey) {
  KeyframeGraphOptions o;
  read_keyframe_graph_options(config::Node::from_string("{drift_fraction: 0.1, max_drift_reach_m: 30, global_min_score: 0.7, "
                                                        "global_min_margin: 0.2, global_cell_m: 0.1, global_search_every: 2}",
                                                        "params"),
                              o);
  EXPECT_DOUBLE_EQ(o.loop_closure.drift_fraction, 0.1);
  EXPECT_DOUBLE_EQ(o.loop_closure.max_drift_reach_m, 30.0);
  EXPECT_DOUBLE_EQ(o.loop_closure.global_min_score, 0.7);
  EXPECT_DOUBLE_EQ(o.loop_closure.global_min_margin, 0.2);
  EXPECT_DOUBLE_EQ(o.loop_closure.global_correlative.cell_m, 0.1);
  EXPECT_EQ(o.loop_closure.global_search_every, 2);
  for (const std::string key : {"global_min_margin: -1", "global_cell_m: 0", "submap_keyframes: -1"}) {
    KeyframeGraphOptions bad;
    try {
      read_keyframe_graph_options(config::Node::from_string("{" + key + "}", "params"), bad);
      ADD_FAILURE() << key << " was accepted";
    } catch (const config::ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find(key.substr(0, key.find(':'))), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace semmap::pose_graph
