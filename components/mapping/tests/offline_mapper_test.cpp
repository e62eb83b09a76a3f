#include <gtest/gtest.h>

#include <cstdio>

#include "semmap/mapping/offline_mapper.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::mapping {
namespace {

struct SimulatedRun {
  std::vector<ScanInput> scans;
  Trajectory truth;
};

// The first leg of the Coop-like route and most of the way back up the next aisle (5 m over),
// people walking: the way back passes within the loop-closure radius of keyframes ~50 back.
SimulatedRun simulate_coop(double duration_s) {
  const sim::BuiltWorld world =
      sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml"));
  sim::SimulationOptions options;
  options.duration_s = duration_s;
  options.lidar.azimuth_step_deg = 1.0;  // 5,760 points per scan: keeps the test quick
  sim::Simulation simulation(world, options);
  SimulatedRun run;
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    sim::RobotFrame frame = simulation.step(i).front();
    frame.scan.stamp_ns = frame.stamp_ns;
    run.truth.push_back({frame.stamp_ns, frame.T_map_sensor});
    run.scans.push_back({std::move(frame.scan), frame.T_odom_sensor});
  }
  return run;
}

MappingResult map_run(const SimulatedRun& run, bool loop_closure) {
  MappingOptions options;
  options.graph.loop_closure.enabled = loop_closure;
  OfflineMapper mapper(options);
  for (const auto& scan : run.scans) mapper.add(scan);
  return mapper.finish();
}

TEST(OfflineMapper, MapsTheSimulatedWarehouseAndClosesLoopsBetweenAisles) {
  const SimulatedRun run = simulate_coop(75.0);
  const MappingResult without = map_run(run, false);
  const MappingResult with = map_run(run, true);
  ASSERT_EQ(with.scan_poses.size(), run.scans.size());
  EXPECT_EQ(with.scans_not_registered, 0u);
  EXPECT_EQ(without.loop_closures, 0u);
  EXPECT_GT(with.loop_closures, 0u);
  std::size_t rejected = 0;
  for (const auto& a : with.loop_closure_attempts) {
    rejected += !a.accepted;
    std::printf("  loop %llu -> %llu: %s (converged %d, overlap %.2f, correction %.3f m %.4f rad, %.1f ms)\n",
                static_cast<unsigned long long>(a.old_keyframe), static_cast<unsigned long long>(a.new_keyframe),
                a.reason.c_str(), a.converged, a.overlap, a.correction_m, a.correction_rad, a.time_ms);
  }
  const double ate_without = absolute_trajectory_error(without.scan_poses, run.truth).translation_m.rmse;
  const double ate_with = absolute_trajectory_error(with.scan_poses, run.truth).translation_m.rmse;
  std::printf("ATE rmse without loop closure %.3f m, with %.3f m (%zu accepted, %zu rejected), %zu keyframes\n",
              ate_without, ate_with, with.loop_closures, rejected, with.keyframe_poses.size());
  // ~75 m driven: a map good to decimetres (pallet slots are 0.8 m wide) either way, and the
  // loop closures must not make it worse beyond noise.
  EXPECT_LT(ate_without, 0.2);  // measured 0.03 m
  EXPECT_LT(ate_with, 0.2);
  EXPECT_LT(ate_with, ate_without + 0.02);
  // The g2o graph holds every keyframe and every edge, and the map cloud is in the map frame.
  EXPECT_EQ(with.graph.vertices.size(), with.keyframe_poses.size());
  EXPECT_EQ(with.graph.edges.size(), with.keyframe_poses.size() - 1 + with.loop_closures);
  EXPECT_EQ(with.map.frame_id, "map");
  EXPECT_GT(with.map.size(), 1000u);
}

}  // namespace
}  // namespace semmap::mapping
