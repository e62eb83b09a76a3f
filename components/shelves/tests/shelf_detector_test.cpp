#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/occupancy/occupancy_mapper.hpp"
#include "semmap/shelves/shelf_detector.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::shelves {
namespace {

struct SimulatedMap {
  sim::BuiltWorld world;
  PointCloud map;  // every 5th scan at its true pose, 5 cm voxels
};

SimulatedMap simulate_map(const std::string& world_name, double duration_s) {
  SimulatedMap r;
  r.world = sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + world_name + ".yaml"));
  sim::SimulationOptions options;
  options.duration_s = duration_s;
  options.lidar.azimuth_step_deg = 0.4;
  sim::Simulation simulation(r.world, options);
  // The static map, as NDT-OM gives it in the seed: occupied voxels of the raytraced map (people
  // walking during the run are cleared by later rays).
  // The static map, as NDT-OM gives it in the seed: the points whose 0.1 m voxel is occupied in
  // the raytraced map (people walking during the run are cleared by later rays).
  occupancy::OccupancyOptions occ;
  occ.max_height_m = 6.0;
  occupancy::OccupancyMapper mapper(occ);
  PointCloud all;
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    sim::RobotFrame frame = simulation.step(i).front();
    if (i % 5 != 0) continue;
    PointCloud scan = voxel_filter(crop_range(frame.scan, 0.5, 30.0), 0.05);
    append(all, transformed(scan, frame.T_map_sensor, "map"));
    if (i % 10 == 0) mapper.add_keyframe(frame.stamp_ns, scan, frame.T_map_sensor);
    if (i % 200 == 0) all = voxel_filter(all, 0.05);
  }
  all = voxel_filter(all, 0.05);
  mapper.update();
  const occupancy::VoxelOccupancyMap& v = *mapper.voxels();
  r.map.frame_id = "map";
  for (const auto& p : all.points) {
    const auto voxel = v.voxel_at(p.cast<double>());
    if (voxel && v.observed(v.index(*voxel)) && v.probability(v.index(*voxel)) >= 0.75) r.map.points.push_back(p);
  }
  return r;
}

struct Counts {
  std::size_t tp = 0, fp = 0, fn = 0;
  double f1() const { return tp ? 2.0 * tp / (2.0 * tp + fp + fn) : 0.0; }
};

// One-to-one within 0.4 m, greedy by distance; truth slots not in production are don't-care.
Counts match(const std::vector<PickSlot>& detected, const std::vector<sim::PickSlot>& truth) {
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t d = 0; d < detected.size(); ++d) {
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const double dist = (detected[d].center_m.head<2>() - truth[t].center_m.head<2>()).norm();
      if (dist <= 0.4) pairs.emplace_back(dist, d, t);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> dused(detected.size()), tused(truth.size());
  Counts c;
  std::size_t ignored = 0;
  for (const auto& [dist, d, t] : pairs) {
    if (dused[d] || tused[t]) continue;
    dused[d] = tused[t] = true;
    if (truth[t].in_production) ++c.tp;
    else ++ignored;
  }
  for (std::size_t d = 0; d < detected.size(); ++d) c.fp += !dused[d];
  for (std::size_t t = 0; t < truth.size(); ++t) c.fn += !tused[t] && truth[t].in_production;
  return c;
}

TEST(ShelfDetector, FindsThePickSlotsOfTheOrklaLikeWarehouse) {
  const SimulatedMap run = simulate_map("orkla_like", 0);
  ShelfOptions options;
  options.aisle_width_m = 4.5;
  options.shape.line_threshold = 0.25;
  const ShelfDetection d = detect_shelves(run.map, options);
  const Counts c = match(d.slots, run.world.pick_slots);
  std::printf("orkla_like: %zu map points, %zu in band, %zu pole points, %zu poles, %zu racks, spacing %.2f m, %zu slots: "
              "TP %zu FP %zu FN %zu F1 %.3f in %.0f ms\n",
              d.points_in, d.points_in_band, d.pole_points, d.poles, d.racks.size(), d.pole_spacing_m, d.slots.size(), c.tp,
              c.fp, c.fn, c.f1(), d.time_ms);
  for (const auto& n : d.notes) std::printf("  note: %s\n", n.c_str());
  for (const auto& rack : d.racks) {
    std::printf("  %s at (%.2f, %.2f) yaw %.1f deg, %.2f x %.2f m, %zu poles, sides %zu:", rack.name.c_str(),
                rack.center_m.x(), rack.center_m.y(), rack.yaw_rad * 180 / M_PI, rack.length_m, rack.depth_m,
                rack.poles_m.size(), rack.accessible_sides.size());
    for (const auto& p : rack.poles_m) std::printf(" (%.2f,%.2f)", p.x(), p.y());
    std::printf("\n");
  }
  EXPECT_GE(c.f1(), 0.9);
}

TEST(ShelfDetector, DISABLED_FindsThePickSlotsOfTheCoopLikeWarehouse) {
  const SimulatedMap run = simulate_map("coop_like", 0);
  ShelfOptions options;
  options.aisle_width_m = 2.2;
  options.shape.line_threshold = 0.75;
  const ShelfDetection d = detect_shelves(run.map, options);
  const Counts c = match(d.slots, run.world.pick_slots);
  std::printf("coop_like: %zu map points, %zu in band, %zu pole points, %zu poles, %zu racks, spacing %.2f m, %zu slots: "
              "TP %zu FP %zu FN %zu F1 %.3f in %.0f ms\n",
              d.points_in, d.points_in_band, d.pole_points, d.poles, d.racks.size(), d.pole_spacing_m, d.slots.size(), c.tp,
              c.fp, c.fn, c.f1(), d.time_ms);
  for (const auto& n : d.notes) std::printf("  note: %s\n", n.c_str());
  EXPECT_GE(c.f1(), 0.9);
}

}  // namespace
}  // namespace semmap::shelves
