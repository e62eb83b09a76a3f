#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/occupancy/map_comparison.hpp"
#include "semmap/occupancy/occupancy_mapper.hpp"
#include "semmap/occupancy/occupancy_render.hpp"
#include "semmap/sim/outputs.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::occupancy {
namespace {

struct SimulatedKeyframes {
  sim::BuiltWorld world;
  std::vector<PointCloud> clouds;  // sensor frame, as the odometry's keyframes carry them
  Trajectory truth;                // T_world_sensor
  std::vector<Eigen::Vector2d> people_m;  // every walker at every step
};

// Coop-like with people walking; a keyframe every second (~1 m), 5 cm voxel-filtered. The lidar
// runs at 1 Hz, so that only the keyframes' scans are ray-cast (a tenth of the work of 10 Hz).
const SimulatedKeyframes& coop_keyframes() {
  static const SimulatedKeyframes run = [] {
    SimulatedKeyframes r;
    r.world = sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml"));
    sim::SimulationOptions options;
    options.duration_s = 60.0;
    options.lidar.azimuth_step_deg = 0.4;
    options.lidar.rate_hz = 1.0;
    sim::Simulation simulation(r.world, options);
    for (std::size_t i = 0; i < simulation.step_count(); ++i) {
      sim::RobotFrame frame = simulation.step(i).front();
      for (const auto& person : simulation.people_at(i)) r.people_m.push_back(person.position_m);
      r.clouds.push_back(voxel_filter(crop_range(frame.scan, 0.5, 60.0), 0.05));
      r.truth.push_back({frame.stamp_ns, frame.T_map_sensor});
    }
    return r;
  }();
  return run;
}

TEST(OccupancyMapper, MatchesTheSimulatorsTrueMapAndLeavesNoTraceOfPeople) {
  const SimulatedKeyframes& run = coop_keyframes();
  OccupancyMapper mapper(OccupancyOptions{});
  for (std::size_t k = 0; k < run.clouds.size(); ++k) mapper.add_keyframe(run.truth[k].stamp_ns, run.clouds[k], run.truth[k].T_frame_body);
  const OccupancyUpdate update = mapper.update();
  EXPECT_TRUE(update.rebuilt);
  EXPECT_EQ(update.keyframes_inserted, run.clouds.size());
  ASSERT_TRUE(mapper.ground());
  EXPECT_NEAR(mapper.ground()->floor_z_m(0, 0), 0.0, 0.02);  // the world's floor is z = 0
  ASSERT_TRUE(mapper.sensor_height_m());
  EXPECT_NEAR(*mapper.sensor_height_m(), 1.2, 0.02);            // the simulated lidar's mount height

  const OccupancyGrid grid = mapper.grid();
  const OccupancyGrid truth = sim::true_occupancy(run.world, 0.1, 0.1, 2.0);
  const MapAgreement a = compare_maps(grid, truth);
  std::printf("%zu keyframes, %zu rays in %.0f ms; %zu cells compared, accuracy %.4f, %zu free as occupied, "
              "%zu occupied as free, %zu known outside the truth\n",
              run.clouds.size(), update.rays.rays, update.time_ms, a.compared, a.accuracy(), a.free_as_occupied,
              a.occupied_as_free, a.unknown_in_reference);
  if (const char* dir = std::getenv("SEMMAP_TEST_IMAGES")) {
    write_occupancy_png(std::string(dir) + "/occupancy_sim.png", grid, run.truth);
    write_occupancy_png(std::string(dir) + "/occupancy_sim_truth.png", truth, run.truth);
    write_comparison_png(std::string(dir) + "/occupancy_sim_comparison.png", grid, truth);
  }
  EXPECT_GT(a.compared, 50000u);
  EXPECT_GE(a.accuracy(), 0.97);

  // People: no cell within 0.25 m of where anyone walked is occupied, among the truly free cells
  // more than 0.3 m from static structure (nearer, the estimate's wall faces can fall one cell off
  // the truth's, and that is not a person's trace).
  const auto clear_of_structure = [&](const Eigen::Vector2d& c) {
    for (int dy = -3; dy <= 3; ++dy) {
      for (int dx = -3; dx <= 3; ++dx) {
        const auto t = truth.cell_at_m(c + Eigen::Vector2d(dx, dy) * 0.1);
        if (!t || truth.at(t->x(), t->y()) != OccupancyGrid::kFree) return false;
      }
    }
    return true;
  };
  std::size_t people_cells = 0, trace = 0;
  for (const Eigen::Vector2d& p : run.people_m) {
    const auto cell = grid.cell_at_m(p);
    if (!cell) continue;
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const int x = cell->x() + dx, y = cell->y() + dy;
        if (!grid.contains(x, y) || (grid.cell_centre_m(x, y) - p).norm() > 0.25) continue;
        if (!clear_of_structure(grid.cell_centre_m(x, y))) continue;
        ++people_cells;
        trace += grid.at(x, y) == OccupancyGrid::kOccupied;
      }
    }
  }
  std::printf("%zu truly free cell visits on people's tracks, %zu of them occupied in the map\n", people_cells, trace);
  EXPECT_GT(people_cells, 1000u);
  EXPECT_EQ(trace, 0u);
}

// A loop closure moves half the keyframes: the rebuilt map equals the one built at the corrected
// poses from the start, so no ghost wall of the old estimate is left.
TEST(OccupancyMapper, RebuildsWhenThePoseGraphMovesKeyframes) {
  const SimulatedKeyframes& run = coop_keyframes();
  const std::size_t n = 20;
  const Eigen::Isometry3d drift(Eigen::Translation3d(0.4, -0.3, 0.0) * Eigen::AngleAxisd(0.03, Eigen::Vector3d::UnitZ()));
  OccupancyMapper corrected_later(OccupancyOptions{}), correct_from_start(OccupancyOptions{});
  Trajectory corrected;
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Isometry3d T = run.truth[k].T_frame_body;
    corrected_later.add_keyframe(run.truth[k].stamp_ns, run.clouds[k], k < n / 2 ? T : drift * T);
    correct_from_start.add_keyframe(run.truth[k].stamp_ns, run.clouds[k], T);
    corrected.push_back(run.truth[k]);
  }
  EXPECT_TRUE(corrected_later.update().rebuilt);
  correct_from_start.update();
  const OccupancyGrid ghosted = corrected_later.grid();
  EXPECT_EQ(corrected_later.set_poses(corrected), n);
  const OccupancyUpdate update = corrected_later.update();
  EXPECT_TRUE(update.rebuilt);
  EXPECT_EQ(update.reason.rfind("10 keyframe(s) moved (up to ", 0), 0u) << update.reason;
  const OccupancyGrid fixed = corrected_later.grid();
  const OccupancyGrid reference = correct_from_start.grid();
  ASSERT_EQ(fixed.width, reference.width);
  ASSERT_EQ(fixed.height, reference.height);
  EXPECT_EQ(fixed.origin_x_m, reference.origin_x_m);
  EXPECT_TRUE(fixed.cells == reference.cells);
  EXPECT_FALSE(ghosted.cells == reference.cells);
  // Poses that did not move: nothing to do.
  const OccupancyUpdate idle = corrected_later.update();
  EXPECT_FALSE(idle.rebuilt);
  EXPECT_EQ(idle.keyframes_inserted, 0u);
}

TEST(OccupancyMapper, InsertsNewKeyframesWithoutRebuildingAndGrowsWhenOneSeesBeyond) {
  const SimulatedKeyframes& run = coop_keyframes();
  OccupancyMapper mapper(OccupancyOptions{});
  mapper.add_keyframe(run.truth[0].stamp_ns, run.clouds[0], run.truth[0].T_frame_body);
  EXPECT_TRUE(mapper.update().rebuilt);
  std::size_t rebuilds = 0;
  for (std::size_t k = 1; k < run.clouds.size(); ++k) {
    mapper.add_keyframe(run.truth[k].stamp_ns, run.clouds[k], run.truth[k].T_frame_body);
    const OccupancyUpdate u = mapper.update();
    EXPECT_EQ(u.keyframes_inserted, u.rebuilt ? k + 1 : 1u);
    rebuilds += u.rebuilt;
  }
  // Growth happens in 10 m steps: a handful of rebuilds over the whole route, not one per keyframe.
  std::printf("%zu keyframes, %zu rebuilds after the first\n", run.clouds.size(), rebuilds);
  EXPECT_LE(rebuilds, 8u);
  EXPECT_EQ(mapper.rebuilds(), rebuilds + 1);
}

TEST(OccupancyMapper, TreatsA2DLaserAsOneLayerWithoutAFloor) {
  PointCloud scan;
  for (int i = 0; i < 180; ++i) {
    const double a = i * M_PI / 180.0;
    scan.points.emplace_back(static_cast<float>(3 * std::cos(a)), static_cast<float>(3 * std::sin(a)), 0.0f);
  }
  OccupancyMapper mapper(OccupancyOptions{});
  // Two scans from the same place: one hit alone does not make a voxel occupied.
  mapper.add_keyframe(0, scan, Eigen::Isometry3d::Identity());
  mapper.add_keyframe(1, scan, Eigen::Isometry3d::Identity());
  mapper.update();
  EXPECT_TRUE(mapper.planar());
  EXPECT_FALSE(mapper.ground());
  ASSERT_TRUE(mapper.voxels());
  EXPECT_EQ(mapper.voxels()->size().z(), 1);
  const OccupancyGrid grid = mapper.grid();
  const auto value_at = [&](double x, double y) {
    const auto c = grid.cell_at_m({x, y});
    return c ? grid.at(c->x(), c->y()) : std::int8_t{-2};  // -2: outside the grid
  };
  EXPECT_EQ(value_at(0.0, 3.0), OccupancyGrid::kOccupied);
  EXPECT_EQ(value_at(0.0, 1.5), OccupancyGrid::kFree);
  EXPECT_EQ(value_at(0.0, -0.5), OccupancyGrid::kUnknown);  // behind the scanner, inside the 1 m margin
  EXPECT_EQ(value_at(0.0, -1.5), -2);
}

TEST(OccupancyMapper, RefusesAMapTooLargeForItsMemoryLimit) {
  OccupancyOptions options;
  options.max_memory_mb = 1;
  OccupancyMapper mapper(options);
  const SimulatedKeyframes& run = coop_keyframes();
  mapper.add_keyframe(run.truth[0].stamp_ns, run.clouds[0], run.truth[0].T_frame_body);
  EXPECT_THROW(mapper.update(), MapTooLarge);
}

// Issue 18: keyframes 141 km apart were a bad_alloc with no cause named.
TEST(OccupancyMapper, KeyframesFarApartAreRefusedNamingTheExtent) {
  PointCloud scan;
  scan.points = {{1.0f, 0.0f, 0.0f}, {0.0f, 1.0f, 0.0f}};
  OccupancyMapper planar(OccupancyOptions{});
  planar.add_keyframe(0, scan, Eigen::Isometry3d::Identity());
  planar.add_keyframe(1, scan, Eigen::Isometry3d(Eigen::Translation3d(100000.0, 100000.0, 0.0)));
  try {
    planar.update();
    FAIL() << "mapped 141 km";
  } catch (const MapTooLarge& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.rfind("occupancy: the keyframes span 100003 x 100003 m: ", 0), 0u) << what;
    EXPECT_NE(what.find(" cells at resolution_m 0.1 m, more than the limit max_grid_cells = 100000000"), std::string::npos)
        << what;
  }
  // In 3D too the extent is checked before the floor is estimated; the floor's own check on its
  // tiles stays for points that no ray reaches.
  PointCloud floor;
  for (int i = 0; i < 400; ++i) floor.points.emplace_back(static_cast<float>(i % 20) * 0.2f, static_cast<float>(i / 20) * 0.2f, -1.0f);
  OccupancyMapper mapper(OccupancyOptions{});
  mapper.add_keyframe(0, floor, Eigen::Isometry3d::Identity());
  mapper.add_keyframe(1, floor, Eigen::Isometry3d(Eigen::Translation3d(100000.0, 100000.0, 0.0)));
  EXPECT_THROW(mapper.update(), MapTooLarge);
  std::vector<Eigen::Vector3d> far_apart;
  for (const double offset_m : {0.0, 100000.0}) {
    for (const Eigen::Vector3f& p : floor.points) far_apart.push_back(p.cast<double>() + Eigen::Vector3d(offset_m, offset_m, 0.0));
  }
  try {
    estimate_floor(far_apart, GroundOptions{}, ResourceLimits{});
    FAIL() << "a floor 141 km across";
  } catch (const std::length_error& e) {
    EXPECT_NE(std::string(e.what()).find("tiles of tile_m 5 m, more than the limit max_grid_cells = 100000000"),
              std::string::npos)
        << e.what();
  }
}

// A planar keyframe: a wall 3 m ahead of the scanner, 2 m wide, its points on cell centres.
PointCloud wall_scan() {
  PointCloud scan;
  for (int i = -10; i < 10; ++i) scan.points.emplace_back(0.1f * static_cast<float>(i) + 0.05f, 3.05f, 0.0f);
  return scan;
}

Eigen::Isometry3d at_xy(double x_m, double y_m) { return Eigen::Isometry3d(Eigen::Translation3d(x_m, y_m, 0.0)); }

// Issue 19: csail's 406 scans carry two stamps and orebro's are all 0. Keyframes of one stamp are
// all kept (one replaced the other: a map of 2 keyframes), and poses of one stamp go to them in order.
TEST(OccupancyMapper, KeyframesThatShareAStampAreAllMappedAndTakeTheirPosesInOrder) {
  OccupancyMapper mapper(OccupancyOptions{});
  for (int k = 0; k < 4; ++k) mapper.add_keyframe(0, wall_scan(), at_xy(0.0, 0.0));
  EXPECT_EQ(mapper.keyframes(), 4u);
  Trajectory poses;
  for (int k = 0; k < 4; ++k) poses.push_back({0, at_xy(2.0 * k, 0.0)});
  EXPECT_EQ(mapper.set_poses(poses), 4u);
  const Trajectory held = mapper.keyframe_poses();
  ASSERT_EQ(held.size(), 4u);
  for (int k = 0; k < 4; ++k) EXPECT_EQ(held[static_cast<std::size_t>(k)].T_frame_body.translation().x(), 2.0 * k);
  EXPECT_EQ(mapper.set_poses({{0, at_xy(9.0, 0.0)}, {5, at_xy(1.0, 0.0)}}), 1u);  // stamp 5: no keyframe
  EXPECT_EQ(mapper.keyframe_poses().front().T_frame_body.translation().x(), 9.0);
  EXPECT_EQ(mapper.update().keyframes_inserted, 4u);
}

// Issue 18: a live node failed for good on one keyframe 141 km away; it now drops that keyframe.
TEST(OccupancyMapper, AKeyframeBeyondTheCellLimitIsDroppedAndTheNextOnesAreStillMapped) {
  OccupancyOptions options;
  options.drop_keyframes_over_limit = true;
  OccupancyMapper mapper(options);
  // Keyframes in pairs from one place: one hit alone does not make a cell occupied.
  mapper.add_keyframe(10, wall_scan(), at_xy(0.0, 0.0));
  mapper.add_keyframe(11, wall_scan(), at_xy(0.0, 0.0));
  ASSERT_EQ(mapper.update().keyframes_inserted, 2u);
  const OccupancyGrid before = mapper.grid();

  mapper.add_keyframe(20, wall_scan(), at_xy(100000.0, 100000.0));
  const OccupancyUpdate far = mapper.update();
  EXPECT_EQ(far.keyframes_inserted, 0u);
  EXPECT_FALSE(far.rebuilt);
  ASSERT_EQ(far.rejected.size(), 1u);
  EXPECT_EQ(far.rejected[0].stamp_ns, 20);
  EXPECT_EQ(far.rejected[0].reason.rfind("the keyframes span ", 0), 0u) << far.rejected[0].reason;
  EXPECT_NE(far.rejected[0].reason.find("more than the limit max_grid_cells = 100000000"), std::string::npos)
      << far.rejected[0].reason;
  EXPECT_EQ(mapper.keyframes(), 2u);
  const OccupancyGrid unchanged = mapper.grid();
  EXPECT_EQ(unchanged.width, before.width);
  EXPECT_EQ(unchanged.height, before.height);
  EXPECT_EQ(unchanged.origin_x_m, before.origin_x_m);
  EXPECT_EQ(unchanged.origin_y_m, before.origin_y_m);
  EXPECT_EQ(unchanged.cells, before.cells);

  mapper.add_keyframe(30, wall_scan(), at_xy(0.5, 0.0));
  mapper.add_keyframe(31, wall_scan(), at_xy(0.5, 0.0));
  const OccupancyUpdate next = mapper.update();
  EXPECT_FALSE(next.rebuilt);
  EXPECT_EQ(next.keyframes_inserted, 2u);
  EXPECT_TRUE(next.rejected.empty());
  const Trajectory held = mapper.keyframe_poses();
  ASSERT_EQ(held.size(), 4u);
  EXPECT_EQ(held[1].stamp_ns, 11);
  EXPECT_EQ(held[2].stamp_ns, 30);
  const OccupancyGrid after = mapper.grid();
  const auto c = after.cell_at_m({1.45, 3.05});  // the second wall reaches 0.5 m further right
  ASSERT_TRUE(c);
  EXPECT_EQ(after.at(c->x(), c->y()), OccupancyGrid::kOccupied);
  EXPECT_NE(before.at(c->x(), c->y()), OccupancyGrid::kOccupied);  // the same grid: no rebuild
}

TEST(OccupancyMapper, RefusingAKeyframeBeyondTheCellLimitLeavesTheMapAsItWas) {
  OccupancyMapper mapper(OccupancyOptions{});  // offline: refuse, do not drop
  mapper.add_keyframe(10, wall_scan(), at_xy(0.0, 0.0));
  mapper.add_keyframe(11, wall_scan(), at_xy(0.0, 0.0));
  mapper.update();
  const OccupancyGrid before = mapper.grid();
  mapper.add_keyframe(20, wall_scan(), at_xy(100000.0, 100000.0));
  EXPECT_THROW(mapper.update(), MapTooLarge);
  EXPECT_EQ(mapper.grid().cells, before.cells);
  EXPECT_EQ(mapper.rebuilds(), 1u);
}

TEST(OccupancyOptions, ValidateNamesTheFieldAndSaysWhatIsWrong) {
  OccupancyOptions options;
  options.band.h_min_m = 2.5;
  ASSERT_TRUE(options.Validate());
  EXPECT_EQ(options.Validate()->field, "h_min_m");
  EXPECT_EQ(options.Validate()->rule, "must be below h_max_m (got h_min_m 2.5 m, h_max_m 2 m)");
  options = {};
  options.resolution_m = -1;
  EXPECT_EQ(options.Validate()->field, "resolution_m");
  EXPECT_THROW(OccupancyMapper{options}, std::invalid_argument);
}

}  // namespace
}  // namespace semmap::occupancy
