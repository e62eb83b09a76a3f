// Ray casting of one lidar scan in a coop-like warehouse: semmap's BVH beside a brute-force loop
// over all boxes, on the same rays, single thread (pinned to one core).
//
//   raycast_bench
//
// The warehouse is built here (no world files yet): a 100 m x 60 m hall with walls; 9 lanes of
// double racks, 50 m long, poles every 2 m on both faces, beams at 1.5, 3 and 4.5 m, pallets on
// ~70 % of the slots (beam levels and floor); 2.2 m aisles; ~200 clutter boxes. The scan is
// VLP-16-like: 16 rings over +-15 deg, 0.192 deg azimuth step (30,000 rays), from 1.2 m in an aisle.
#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <optional>
#include <random>
#include <span>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>

#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/lidar.hpp"
#include "semmap/sim/raycaster.hpp"

namespace {

using semmap::sim::Box;
using semmap::sim::Raycaster;
using semmap::sim::RayHit;
using semmap::sim::SurfaceLabel;
using Clock = std::chrono::steady_clock;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// Layout (map frame: hall x in [0, 100], y in [0, 60]).
constexpr double kHallX = 100.0, kHallY = 60.0, kWallHeight = 10.0, kWallThickness = 0.3;
constexpr int kLanes = 9;
constexpr double kLaneX0 = 25.0, kLaneLength = 50.0;  // racks from x = 25 to 75
constexpr double kPolePitch = 2.0, kPoleHalf = 0.05, kPoleHeight = 6.0;
constexpr double kRackDepth = 1.25;                   // one side of a double rack; two back to back
constexpr double kAisle = 2.2;
constexpr double kLaneY0 = 10.0;
constexpr double kLanePitch = 2 * kRackDepth + kAisle;  // 4.7 m
constexpr double kBeamLevels[3] = {1.5, 3.0, 4.5};
constexpr double kBeamHalfHeight = 0.05;

Box box(double x, double y, double z, double hx, double hy, double hz, double yaw, SurfaceLabel label) {
  Box b;
  b.center_m = {x, y, z};
  b.half_size_m = {hx, hy, hz};
  b.yaw_rad = yaw;
  b.label = label;
  return b;
}

std::vector<Box> build_warehouse() {
  std::vector<Box> boxes;
  const double t = kWallThickness / 2, h = kWallHeight / 2;
  boxes.push_back(box(kHallX / 2, -t, h, kHallX / 2 + 2 * t, t, h, 0, SurfaceLabel::kWall));
  boxes.push_back(box(kHallX / 2, kHallY + t, h, kHallX / 2 + 2 * t, t, h, 0, SurfaceLabel::kWall));
  boxes.push_back(box(-t, kHallY / 2, h, t, kHallY / 2, h, 0, SurfaceLabel::kWall));
  boxes.push_back(box(kHallX + t, kHallY / 2, h, t, kHallY / 2, h, 0, SurfaceLabel::kWall));

  std::mt19937 rng(42);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  const int bays = static_cast<int>(kLaneLength / kPolePitch);  // 25
  for (int lane = 0; lane < kLanes; ++lane) {
    const double y_lo = kLaneY0 + lane * kLanePitch;           // face towards -y
    const double faces[2] = {y_lo, y_lo + 2 * kRackDepth};      // and towards +y
    for (int f = 0; f < 2; ++f) {
      const double yf = faces[f];
      const double inward = f == 0 ? 1.0 : -1.0;  // from the face into the rack
      for (int p = 0; p <= bays; ++p) {
        boxes.push_back(box(kLaneX0 + p * kPolePitch, yf, kPoleHeight / 2, kPoleHalf, kPoleHalf, kPoleHeight / 2, 0,
                            SurfaceLabel::kRackPole));
      }
      for (int bay = 0; bay < bays; ++bay) {
        const double x0 = kLaneX0 + bay * kPolePitch;
        for (const double level : kBeamLevels) {
          boxes.push_back(box(x0 + kPolePitch / 2, yf, level, kPolePitch / 2 - kPoleHalf, 0.05, kBeamHalfHeight, 0,
                              SurfaceLabel::kRackBeam));
        }
        // Two pallet slots per bay and level (floor and the three beams), 1.2 m deep into the rack.
        for (int level = 0; level < 4; ++level) {
          const double z_bottom = level == 0 ? 0.0 : kBeamLevels[level - 1] + kBeamHalfHeight;
          for (int slot = 0; slot < 2; ++slot) {
            if (u01(rng) >= 0.7) continue;
            boxes.push_back(box(x0 + 0.5 + slot * 1.0, yf + inward * (kPoleHalf + 0.6), z_bottom + 0.6, 0.4, 0.6, 0.6,
                                0, SurfaceLabel::kPallet));
          }
        }
      }
    }
  }
  // Clutter in the open areas at both ends of the racks: trucks, machines, stacked goods.
  std::uniform_real_distribution<double> ux(1.0, kLaneX0 - 2.0), uy(1.0, kHallY - 1.0), uh(0.2, 1.2),
      uyaw(-kPi, kPi);
  for (int i = 0; i < 200; ++i) {
    double x = ux(rng);
    if (i % 2 == 1) x = kHallX - x;
    const double hz = uh(rng);
    boxes.push_back(box(x, uy(rng), hz, uh(rng), uh(rng), hz, i % 3 == 0 ? 0.0 : uyaw(rng), SurfaceLabel::kClutter));
  }
  return boxes;
}

// The peer: every box tested for every ray (yaw's cosine and sine precomputed), same rules as
// Raycaster::cast (a box is hit at its entry within (min, max]; a box holding the origin gives nothing).
struct BruteBox {
  Box box;
  double c, s;
};

std::optional<RayHit> brute_force(const std::vector<BruteBox>& boxes, const Eigen::Vector3d& o,
                                  const Eigen::Vector3d& d, double min_r, double max_r) {
  std::optional<RayHit> best;
  double best_t = max_r;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const BruteBox& b = boxes[i];
    const Eigen::Vector3d p = o - b.box.center_m;
    const double lo[3] = {b.c * p.x() + b.s * p.y(), -b.s * p.x() + b.c * p.y(), p.z()};
    const double ld[3] = {b.c * d.x() + b.s * d.y(), -b.s * d.x() + b.c * d.y(), d.z()};
    double t0 = -1e300, t1 = 1e300;
    bool miss = false;
    for (int a = 0; a < 3 && !miss; ++a) {
      const double h = b.box.half_size_m[a];
      if (ld[a] == 0.0) {
        miss = std::abs(lo[a]) > h;
        continue;
      }
      const double ta = (-h - lo[a]) / ld[a], tb = (h - lo[a]) / ld[a];
      t0 = std::max(t0, std::min(ta, tb));
      t1 = std::min(t1, std::max(ta, tb));
    }
    if (miss || t0 > t1 || t0 <= min_r || t0 <= 0.0 || t0 > best_t || (best && t0 == best_t)) continue;
    best_t = t0;
    best = RayHit{t0, b.box.label, static_cast<int>(i), false};
  }
  if (o.z() > 0 && d.z() < 0) {
    const double t = -o.z() / d.z();
    if (t > min_r && t <= max_r && (!best || t < best_t)) best = RayHit{t, SurfaceLabel::kFloor, -1, false};
  }
  return best;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 == 1 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

}  // namespace

int main() {
  // One core, one thread.
  cpu_set_t cpus;
  CPU_ZERO(&cpus);
  CPU_SET(0, &cpus);
  const bool pinned = sched_setaffinity(0, sizeof(cpus), &cpus) == 0;

  const std::vector<Box> boxes = build_warehouse();

  // Build time: best of 5.
  double build_s = 1e9;
  std::optional<Raycaster> raycaster;
  for (int rep = 0; rep < 5; ++rep) {
    const auto t0 = Clock::now();
    raycaster.emplace(boxes, true);
    build_s = std::min(build_s, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const Raycaster& rc = *raycaster;

  // VLP-16-like scan from the middle of the aisle between lanes 4 and 5, 1.2 m above the floor.
  constexpr int kRings = 16, kSteps = 1875;
  constexpr double kMinRange = 0.5, kMaxRange = 100.0;
  const Eigen::Vector3d origin(kLaneX0 + 0.4 * kLaneLength, kLaneY0 + 4 * kLanePitch + 2 * kRackDepth + kAisle / 2,
                               1.2);
  std::vector<Eigen::Vector3d> dirs;
  dirs.reserve(kRings * kSteps);
  for (int ring = 0; ring < kRings; ++ring) {
    const double el = (-15.0 + 2.0 * ring) * kDeg;
    for (int j = 0; j < kSteps; ++j) {
      const double az = j * 0.192 * kDeg;
      dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  std::vector<std::optional<RayHit>> hits(dirs.size());

  constexpr int kReps = 50;
  std::vector<double> scan_s;
  for (int rep = 0; rep < kReps; ++rep) {
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < dirs.size(); ++i) hits[i] = rc.cast(origin, dirs[i], kMinRange, kMaxRange);
    scan_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::vector<double> many_s;
  std::vector<std::optional<RayHit>> hits_many(dirs.size());
  for (int rep = 0; rep < kReps; ++rep) {
    const auto t0 = Clock::now();
    rc.cast_many(origin, dirs, kMinRange, kMaxRange, hits_many);
    many_s.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  const double best_scan = *std::min_element(scan_s.begin(), scan_s.end());
  const double median_scan = median(scan_s);
  const double best_many = *std::min_element(many_s.begin(), many_s.end());

  std::size_t n_hit = 0, n_floor = 0, n_rack = 0;
  for (const auto& h : hits) {
    if (!h) continue;
    ++n_hit;
    if (h->label == SurfaceLabel::kFloor) ++n_floor;
    if (h->label == SurfaceLabel::kRackPole || h->label == SurfaceLabel::kRackBeam || h->label == SurfaceLabel::kPallet)
      ++n_rack;
  }

  // Brute force over all boxes, first ring only (the lowest, -15 deg), same rays; 3 repetitions.
  const std::span<const Eigen::Vector3d> ring0(dirs.data(), kSteps);
  std::vector<BruteBox> brute_boxes;
  for (const Box& b : boxes) brute_boxes.push_back({b, std::cos(b.yaw_rad), std::sin(b.yaw_rad)});
  std::vector<std::optional<RayHit>> brute(kSteps);
  double brute_s = 1e9;
  for (int rep = 0; rep < 3; ++rep) {
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < ring0.size(); ++i) brute[i] = brute_force(brute_boxes, origin, ring0[i], kMinRange, kMaxRange);
    brute_s = std::min(brute_s, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  double bvh_ring0_s = 1e9;
  std::vector<std::optional<RayHit>> ring_hits(kSteps);
  for (int rep = 0; rep < kReps; ++rep) {
    const auto t0 = Clock::now();
    for (std::size_t i = 0; i < ring0.size(); ++i) ring_hits[i] = rc.cast(origin, ring0[i], kMinRange, kMaxRange);
    bvh_ring0_s = std::min(bvh_ring0_s, std::chrono::duration<double>(Clock::now() - t0).count());
  }
  auto same = [](const std::optional<RayHit>& x, const std::optional<RayHit>& y) {
    return x.has_value() == y.has_value() &&
           (!x || (std::abs(x->range_m - y->range_m) <= 1e-9 && x->box_index == y->box_index));
  };
  std::size_t mismatches = 0;
  for (std::size_t i = 0; i < ring0.size(); ++i) mismatches += same(ring_hits[i], brute[i]) ? 0 : 1;
  for (std::size_t i = 0; i < dirs.size(); ++i) mismatches += same(hits_many[i], hits[i]) ? 0 : 1;

  const double rays = static_cast<double>(dirs.size());
  const double ring_rays = static_cast<double>(ring0.size());
  std::printf("| what | value |\n|---|---|\n");
  std::printf("| boxes (walls, rack poles/beams, pallets, clutter) | %zu |\n", boxes.size());
  std::printf("| BVH nodes | %zu |\n", rc.node_count());
  std::printf("| BVH build time (best of 5) | %.2f ms |\n", build_s * 1e3);
  std::printf("| scan | %d rings x %d = %zu rays, range %.1f-%.0f m, sensor at (%.1f, %.2f, %.1f) m |\n", kRings,
              kSteps, dirs.size(), kMinRange, kMaxRange, origin.x(), origin.y(), origin.z());
  std::printf("| thread | 1 (%s) |\n", pinned ? "pinned to CPU 0" : "not pinned");
  std::printf("| hits: total / floor / racks+pallets | %zu / %zu / %zu |\n", n_hit, n_floor, n_rack);
  std::printf("| semmap BVH, one scan, cast() per ray: best of %d | %.2f ms |\n", kReps, best_scan * 1e3);
  std::printf("| semmap BVH, one scan, cast() per ray: median of %d | %.2f ms |\n", kReps, median_scan * 1e3);
  std::printf("| semmap BVH, one scan, cast_many(): best of %d | %.2f ms |\n", kReps, best_many * 1e3);
  std::printf("| semmap BVH rays/s (best) | %.2f M |\n", rays / best_scan * 1e-6);
  std::printf("| target: one scan < 20 ms | %s |\n", best_scan < 0.020 && median_scan < 0.020 ? "met" : "MISSED");
  std::printf("| semmap BVH vs brute force, same rays (ring 1, %zu rays): BVH | %.3f ms (%.2f M rays/s) |\n",
              ring0.size(), bvh_ring0_s * 1e3, ring_rays / bvh_ring0_s * 1e-6);
  std::printf("| semmap BVH vs brute force, same rays (ring 1, %zu rays): brute force, %zu boxes per ray | %.1f ms "
              "(%.3f M rays/s) |\n",
              ring0.size(), boxes.size(), brute_s * 1e3, ring_rays / brute_s * 1e-6);
  std::printf("| speed-up BVH / brute force | %.0fx |\n", brute_s / bvh_ring0_s);
  std::printf("| results differing (BVH vs brute force, cast vs cast_many) | %zu |\n", mismatches);

  // The shipped world itself, through the simulator's lidar model (noise, dropouts, people).
  const std::string world_path = std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml";
  const semmap::sim::BuiltWorld coop = semmap::sim::build_world(semmap::sim::read_world(world_path));
  const Raycaster coop_raycaster(coop.boxes);
  semmap::sim::LidarOptions lidar;
  lidar.azimuth_step_deg = 0.192;  // 1875 steps x 16 rings = 30,000 rays
  std::mt19937 noise_rng(1);
  const Eigen::Isometry3d T_map_sensor =
      Eigen::Translation3d(30.0, 17.775, lidar.mount_height_m) * Eigen::AngleAxisd(0.0, Eigen::Vector3d::UnitZ());
  const std::vector<Box> nobody;
  std::vector<double> world_times;
  std::size_t world_points = 0;
  for (int r = 0; r < kReps; ++r) {
    const auto t0 = Clock::now();
    world_points = semmap::sim::simulate_scan(coop_raycaster, T_map_sensor, lidar, nobody, noise_rng).size();
    world_times.push_back(std::chrono::duration<double>(Clock::now() - t0).count());
  }
  std::printf("| config/worlds/coop_like.yaml: boxes / BVH nodes | %zu / %zu |\n", coop.boxes.size(),
              coop_raycaster.node_count());
  std::printf("| coop_like: one 30,000-ray scan with simulate_scan() (noise, dropouts) from an aisle: best / median "
              "of %d | %.2f / %.2f ms (%zu points) |\n",
              kReps, *std::min_element(world_times.begin(), world_times.end()) * 1e3, median(world_times) * 1e3,
              world_points);
  return mismatches == 0 ? 0 : 1;
}
