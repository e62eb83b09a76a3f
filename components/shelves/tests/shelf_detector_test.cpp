// Shelf detection on the simulator's warehouses, on the map cloud a robot with perfect poses
// would build (scans along the whole route at their true poses, 0.5-60 m, 0.1 m voxels: like the simulator's
// true_map.pcd), scored against the simulator's pick-slots (one-to-one within 0.4 m).
#include <gtest/gtest.h>

#include <cstdio>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/shelves/shelf_detector.hpp"
#include "semmap/shelves/site_profile.hpp"
#include "semmap/shelves/slot_evaluation.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::shelves {
namespace {

struct SimulatedMap {
  sim::BuiltWorld world;
  PointCloud map;
};

SimulatedMap simulate_map(const std::string& world_name) {
  SimulatedMap r;
  r.world = sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + world_name + ".yaml"));
  sim::SimulationOptions options;
  options.lidar.azimuth_step_deg = 0.4;  // half the default's rays: twice as fast, same poles
  // A scan every 0.4 s (~0.4 m of route) instead of 0.1 s: a quarter of the ray casting, and the
  // 0.1 m voxel map holds the same poles (coop_like 546 of 552 slots against 552 at 10 Hz).
  options.lidar.rate_hz = 2.5;
  sim::Simulation simulation(r.world, options);
  r.map.frame_id = "map";
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    const sim::RobotFrame frame = simulation.step(i).front();
    append(r.map, transformed(crop_range(frame.scan, 0.5, 60.0), frame.T_map_sensor, "map"));
    if (i % 50 == 49) r.map = voxel_filter(r.map, 0.1);
  }
  r.map = voxel_filter(r.map, 0.1);
  return r;
}

SlotEvaluation detect_and_score(const std::string& world, const std::string& site) {
  const SimulatedMap run = simulate_map(world);
  const SiteProfile profile = read_site_profile(std::string(SEMMAP_SOURCE_DIR) + "/config/sites/" + site + ".yaml");
  const ShelfDetection d = detect_shelves(run.map, profile.options);
  std::vector<PickSlot> truth;
  for (const auto& s : run.world.pick_slots) truth.push_back(s);
  const SlotEvaluation e = evaluate_slots(d.slots, truth, SlotEvaluationOptions{});
  std::printf("%s: %zu map points, %zu poles, %zu racks, spacing %.2f m, %zu slots: TP %zu FP %zu FN %zu F1 %.3f in %.1f s\n",
              world.c_str(), d.points_in, d.poles, d.racks.size(), d.pole_spacing_m, d.slots.size(), e.true_positives,
              e.false_positives, e.false_negatives, e.f1, d.time_ms / 1000.0);
  for (const auto& rack : d.racks) {
    std::printf("  %s at (%.2f, %.2f) yaw %.2f deg, %.2f x %.2f m, %d bays of %.2f m\n", rack.name.c_str(), rack.center_m.x(),
                rack.center_m.y(), rack.yaw_rad * 180 / M_PI, rack.length_m, rack.depth_m, rack.bays, rack.pole_spacing_m);
  }
  return e;
}

TEST(ShelfDetector, FindsThePickSlotsOfTheOrklaLikeWarehouse) {
  // Measured 105 of 105 with no false positive (docs/methods/shelves.md); the seed's 0.98 is the bar.
  EXPECT_GE(detect_and_score("orkla_like", "orkla").f1, 0.98);
}

TEST(ShelfDetector, FindsThePickSlotsOfTheCoopLikeWarehouse) {
  // Measured 546 of 552 with no false positive at 2.5 Hz (the seed reports > 0.99 at Coop).
  EXPECT_GE(detect_and_score("coop_like", "coop").f1, 0.98);
}

}  // namespace
}  // namespace semmap::shelves
