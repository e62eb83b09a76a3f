// 3D occupancy mapping: semmap's VoxelOccupancyMap::insert_scan beside OctoMap's
// octomap::OcTree::insertPointCloud on the same scans at the same resolution, in the same run,
// on one core. Printed as markdown tables.
//
// Scans: the coop_like warehouse (config/worlds/coop_like.yaml) simulated with people walking
// (lidar.azimuth_step_deg 0.4), a keyframe every 10th scan (~1 m apart) at its true pose
// T_map_sensor, voxel_filter(crop_range(scan, 0.5, 60), 0.05) - as the occupancy tests build them.
// Simulated first and kept in memory (the simulator is not timed). The process is pinned to one CPU
// (sched_setaffinity); semmap and OctoMap (Debian's liboctomap, built without OpenMP) both run on
// one thread.
//
// Both use OctoMap's default sensor model: p_hit 0.7, p_miss 0.4, clamping 0.1192 / 0.971 (semmap's
// SensorModelOptions defaults are these; the program prints OctoMap's values as read from the tree),
// max range 30 m (a longer ray is free up to 30 m, no hit), occupied when log-odds > 0.
// - semmap: the dense grid is sized as OccupancyMapper sizes it: the x-y area the keyframes' points
//   reach (clipped to 30 m from their sensor) plus a 1 m margin, z from two voxels under the floor
//   (z = 0 in this world) to 6 m above it. Timed apart: construction (the zeroed memory comes
//   fresh from the kernel, so it costs almost nothing), page-in (clear() on the new grid, which
//   faults all its pages in), the insertion itself into that grid ("insert", the figure compared),
//   and "cold": construction + insertion into a fresh grid without clear(), what OccupancyMapper's
//   rebuild costs, where the pages the rays reach fault in during the insertion.
// - OctoMap: OcTree(res) in its normal configuration, insertPointCloud(cloud in the sensor frame,
//   sensor origin, pose, maxrange 30, lazy_eval false, discretize false); discretize true (its
//   documented faster mode for dense clouds: endpoints snapped to voxel centres and deduplicated
//   first) is reported as a second figure. The tree's construction is included (it allocates
//   nothing up front; its nodes are allocated during the insertion). OctoMap's templates (the
//   insertion's hot path) are compiled into this program with the project's Release flags.
//
// Rays/s = finite points inserted / wall time of the insertion. Thread CPU time is printed too: the
// machine is shared, and wall time above CPU time means the pinned CPU was busy with other work.
//
// Agreement: after inserting the same scans, every voxel both maps observed (OctoMap's leaves,
// pruned ones expanded to voxels, inside semmap's grid) is compared: occupied (log-odds > 0 in
// semmap, isNodeOccupied in OctoMap) or free.
//
// Sizes: all keyframes (default 20, ~20 m of route) at 0.2, 0.1 and 0.05 m; a quarter, half and all
// of them at 0.1 m. OctoMap's cost (~40 us a ray at 0.1 m, ~130 us at 0.05 m on the shared machine)
// is what keeps the default run near 2 minutes; --keyframes 60 is the longer route (~6 min).
//
// Options: --quick (3 keyframes, < 30 s), --out DIR (occupancy_bench.md and .csv), --keyframes N
// (default 20), --repeat N (best of N timings).

#include <sched.h>
#include <time.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>

#include <octomap/OcTree.h>
#include <octomap/Pointcloud.h>

#include "pin_cpu.hpp"
#include "semmap/core/cloud_filters.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/occupancy/voxel_occupancy.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace {

using namespace semmap;
using Clock = std::chrono::steady_clock;

constexpr double kMaxRange_m = 30.0;   // semmap's SensorModelOptions default; OctoMap's maxrange
constexpr double kMaxHeight_m = 6.0;   // OccupancyOptions::max_height_m
constexpr double kMargin_m = 1.0;      // OccupancyOptions::margin_m
constexpr double kFloor_m = 0.0;       // the simulated world's floor

// Markdown to stdout (and to --out), CSV rows to --out.
struct Report {
  std::string md;
  std::string csv = "section,keyframes,resolution_m,method,rays,setup_ms,touch_ms,cold_ms,insert_ms,insert_cpu_ms,rays_per_s,memory_bytes\n";
  void print(const char* fmt, ...) __attribute__((format(printf, 2, 3))) {
    char buf[4096];
    va_list args;
    va_start(args, fmt);
    std::vsnprintf(buf, sizeof buf, fmt, args);
    va_end(args);
    md += buf;
    std::fputs(buf, stdout);
    std::fflush(stdout);
  }
};

double cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) * 1e3 + static_cast<double>(ts.tv_nsec) * 1e-6;
}

struct Stopwatch {
  Clock::time_point wall0 = Clock::now();
  double cpu0 = cpu_ms();
  double wall() const { return std::chrono::duration<double, std::milli>(Clock::now() - wall0).count(); }
  double cpu() const { return cpu_ms() - cpu0; }
};

struct Keyframes {
  std::vector<PointCloud> clouds;  // sensor frame
  Trajectory truth;                // T_map_sensor
  std::vector<octomap::Pointcloud> octo_clouds;  // the same points, converted outside the timing
  std::vector<octomap::pose6d> octo_poses;
  double path_m = 0.0;
  double simulate_s = 0.0;
};

Keyframes simulate(std::size_t keyframes) {
  const Stopwatch sw;
  const sim::BuiltWorld world =
      sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/coop_like.yaml"));
  sim::SimulationOptions options;
  options.duration_s = static_cast<double>(keyframes) * 10.0 / options.lidar.rate_hz;
  options.lidar.azimuth_step_deg = 0.4;
  sim::Simulation simulation(world, options);
  Keyframes k;
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    sim::RobotFrame frame = simulation.step(i).front();
    if (i % 10 != 0) continue;
    if (k.clouds.size() == keyframes) break;
    if (!k.truth.empty()) k.path_m += (frame.T_map_sensor.translation() - k.truth.back().T_frame_body.translation()).norm();
    k.clouds.push_back(voxel_filter(crop_range(frame.scan, 0.5, 60.0), 0.05));
    k.truth.push_back({frame.stamp_ns, frame.T_map_sensor});
  }
  for (std::size_t i = 0; i < k.clouds.size(); ++i) {
    octomap::Pointcloud pc;
    pc.reserve(k.clouds[i].size());
    for (const Eigen::Vector3f& p : k.clouds[i].points) pc.push_back(p.x(), p.y(), p.z());
    k.octo_clouds.push_back(std::move(pc));
    const Eigen::Isometry3d& T = k.truth[i].T_frame_body;
    const Eigen::Quaterniond q(T.linear());
    k.octo_poses.emplace_back(
        octomath::Vector3(static_cast<float>(T.translation().x()), static_cast<float>(T.translation().y()),
                          static_cast<float>(T.translation().z())),
        octomath::Quaternion(static_cast<float>(q.w()), static_cast<float>(q.x()), static_cast<float>(q.y()),
                             static_cast<float>(q.z())));
  }
  k.simulate_s = sw.wall() / 1000.0;
  return k;
}

// The grid OccupancyMapper would allocate for the first n keyframes (with the floor known).
occupancy::Bounds3 bounds_of(const Keyframes& k, std::size_t n, double resolution_m, double max_height_m) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity()), hi = -lo;
  const Eigen::Vector3d r = Eigen::Vector3d::Constant(kMaxRange_m);
  for (std::size_t i = 0; i < n; ++i) {
    const Eigen::Isometry3d& T = k.truth[i].T_frame_body;
    const Eigen::Vector3d origin = T * k.clouds[i].sensor_origin;
    lo = lo.cwiseMin(origin);
    hi = hi.cwiseMax(origin);
    for (const Eigen::Vector3f& p : k.clouds[i].points) {
      const Eigen::Vector3d q = T * p.cast<double>();
      lo = lo.cwiseMin(q.cwiseMax(origin - r));
      hi = hi.cwiseMax(q.cwiseMin(origin + r));
    }
  }
  occupancy::Bounds3 b{lo, hi};
  b.min_m.head<2>().array() -= kMargin_m;
  b.max_m.head<2>().array() += kMargin_m;
  b.min_m.z() = kFloor_m - 2 * resolution_m;
  b.max_m.z() = kFloor_m + max_height_m;
  return b;
}

struct Timed {
  double setup_ms = 0.0;   // semmap: grid construction; OctoMap: tree construction
  double touch_ms = 0.0;   // semmap: clear() on the new grid, which brings all its pages into memory
  double cold_ms = 0.0;    // semmap: construction + insertion into the fresh grid, no clear() between
  double insert_ms = 0.0;  // wall
  double insert_cpu_ms = 0.0;
  std::size_t memory_bytes = 0;
};

struct SemmapRun {
  Timed t;
  occupancy::ScanInsertStats stats;
  std::size_t voxels = 0;
  Eigen::Vector3i size = Eigen::Vector3i::Zero();
  std::shared_ptr<occupancy::VoxelOccupancyMap> map;  // of the last repetition
};

SemmapRun run_semmap(const Keyframes& k, std::size_t n, double res, double max_height_m, int repeat) {
  SemmapRun best;
  for (int rep = 0; rep < repeat; ++rep) {
    best.map.reset();
    SemmapRun r;
    const occupancy::Bounds3 bounds = bounds_of(k, n, res, max_height_m);
    const occupancy::SensorModelOptions model;
    const std::size_t max_bytes = std::size_t{16} << 30;
    {
      // Cold: what OccupancyMapper's rebuild does. The grid's zeroed memory comes fresh from the
      // kernel (calloc-like), so its pages fault in during the insertion, where rays first touch them.
      const Stopwatch cold;
      occupancy::VoxelOccupancyMap fresh(bounds, res, model, max_bytes);
      for (std::size_t i = 0; i < n; ++i) fresh.insert_scan(k.clouds[i], k.truth[i].T_frame_body);
      r.t.cold_ms = cold.wall();
    }
    const Stopwatch setup;
    r.map = std::make_unique<occupancy::VoxelOccupancyMap>(bounds, res, model, max_bytes);
    r.t.setup_ms = setup.wall();
    const Stopwatch touch;
    r.map->clear();
    r.t.touch_ms = touch.wall();
    // Warm: the insertion itself, into a grid whose pages are in memory.
    const Stopwatch sw;
    for (std::size_t i = 0; i < n; ++i) {
      const occupancy::ScanInsertStats s = r.map->insert_scan(k.clouds[i], k.truth[i].T_frame_body);
      r.stats.rays += s.rays;
      r.stats.hits += s.hits;
      r.stats.cut_rays += s.cut_rays;
      r.stats.voxels_hit += s.voxels_hit;
      r.stats.voxels_missed += s.voxels_missed;
    }
    r.t.insert_ms = sw.wall();
    r.t.insert_cpu_ms = sw.cpu();
    r.t.memory_bytes = r.map->bytes();
    r.voxels = r.map->voxel_count();
    r.size = r.map->size();
    if (rep == 0 || r.t.insert_ms < best.t.insert_ms) {
      best = std::move(r);
    } else {
      best.map = std::move(r.map);  // the maps are identical; keep one
    }
  }
  return best;
}

struct OctoRun {
  Timed t;
  std::size_t nodes = 0, leaves = 0;
  std::shared_ptr<octomap::OcTree> tree;  // of the last repetition
};

OctoRun run_octomap(const Keyframes& k, std::size_t n, double res, bool discretize, int repeat) {
  OctoRun best;
  for (int rep = 0; rep < repeat; ++rep) {
    best.tree.reset();
    OctoRun r;
    const Stopwatch sw;
    r.tree = std::make_unique<octomap::OcTree>(res);
    r.t.setup_ms = sw.wall();
    for (std::size_t i = 0; i < n; ++i) {
      const Eigen::Vector3d& o = k.clouds[i].sensor_origin;
      r.tree->insertPointCloud(k.octo_clouds[i],
                               octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()), static_cast<float>(o.z())),
                               k.octo_poses[i], kMaxRange_m, /*lazy_eval=*/false, discretize);
    }
    r.t.insert_ms = sw.wall();
    r.t.insert_cpu_ms = sw.cpu();
    r.t.memory_bytes = r.tree->memoryUsage();
    r.nodes = r.tree->size();
    r.leaves = r.tree->getNumLeafNodes();
    if (rep == 0 || r.t.insert_ms < best.t.insert_ms) {
      best = std::move(r);
    } else {
      best.tree = std::move(r.tree);
    }
  }
  return best;
}

struct Agreement {
  std::size_t both = 0, agree = 0;
  std::size_t semmap_occ_octo_free = 0, semmap_free_octo_occ = 0;
  std::size_t occ_both = 0, occ_either = 0;
  std::size_t semmap_only = 0, octo_only = 0;  // observed by one of them (inside semmap's grid)
  std::size_t octo_outside = 0;                // OctoMap voxels outside semmap's grid (above 6 m, ...)
  double share() const { return both ? static_cast<double>(agree) / static_cast<double>(both) : 0.0; }
  double occupied_iou() const { return occ_either ? static_cast<double>(occ_both) / static_cast<double>(occ_either) : 0.0; }
};

Agreement compare(const occupancy::VoxelOccupancyMap& map, const octomap::OcTree& tree) {
  Agreement a;
  const double res = map.resolution_m();
  std::size_t semmap_observed = 0;
  for (std::size_t i = 0; i < map.voxel_count(); ++i) semmap_observed += map.observed(i);
  for (auto it = tree.begin_leafs(), end = tree.end_leafs(); it != end; ++it) {
    const bool octo_occ = tree.isNodeOccupied(*it);
    const double size = it.getSize();
    const auto cells = static_cast<int>(std::lround(size / res));
    const octomap::point3d c = it.getCoordinate();
    const Eigen::Vector3d first = Eigen::Vector3d(c.x(), c.y(), c.z()) - Eigen::Vector3d::Constant(size / 2 - res / 2);
    for (int z = 0; z < cells; ++z) {
      for (int y = 0; y < cells; ++y) {
        for (int x = 0; x < cells; ++x) {
          const auto v = map.voxel_at(first + Eigen::Vector3d(x, y, z) * res);
          if (!v) {
            ++a.octo_outside;
            continue;
          }
          const std::size_t i = map.index(*v);
          if (!map.observed(i)) {
            ++a.octo_only;
            continue;
          }
          ++a.both;
          const bool semmap_occ = map.log_odds(i) > 0.0f;
          a.agree += semmap_occ == octo_occ;
          a.semmap_occ_octo_free += semmap_occ && !octo_occ;
          a.semmap_free_octo_occ += !semmap_occ && octo_occ;
          a.occ_both += semmap_occ && octo_occ;
          a.occ_either += semmap_occ || octo_occ;
        }
      }
    }
  }
  a.semmap_only = semmap_observed - a.both;
  return a;
}

struct Config {
  std::size_t keyframes = 0;
  double res = 0.1;
  SemmapRun semmap;
  OctoRun octo, octo_disc;
  Agreement agree, agree_disc;
};

double rate(std::size_t rays, double ms) { return ms > 0 ? 1000.0 * static_cast<double>(rays) / ms : 0.0; }
std::string mib(std::size_t bytes) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.1f MiB", static_cast<double>(bytes) / (1024.0 * 1024.0));
  return buf;
}
std::string mrays(std::size_t rays, double ms) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.0f k", rate(rays, ms) / 1e3);
  return buf;
}

Config measure(const Keyframes& k, std::size_t n, double res, int repeat, bool agreement, Report& report) {
  Config c;
  c.keyframes = n;
  c.res = res;
  std::fprintf(stderr, "  %zu keyframes at %.2f m: semmap", n, res);
  c.semmap = run_semmap(k, n, res, kMaxHeight_m, repeat);
  std::fprintf(stderr, " %.0f ms, OctoMap", c.semmap.t.insert_ms);
  c.octo = run_octomap(k, n, res, false, repeat);
  std::fprintf(stderr, " %.0f ms, OctoMap discretize", c.octo.t.insert_ms);
  c.octo_disc = run_octomap(k, n, res, true, repeat);
  std::fprintf(stderr, " %.0f ms\n", c.octo_disc.t.insert_ms);
  if (agreement) {
    c.agree = compare(*c.semmap.map, *c.octo.tree);
    c.agree_disc = compare(*c.semmap.map, *c.octo_disc.tree);
  }
  const std::size_t rays = c.semmap.stats.rays;
  auto csv = [&](const char* method, const Timed& t) {
    char buf[512];
    std::snprintf(buf, sizeof buf, "insert,%zu,%.3f,%s,%zu,%.3f,%.3f,%.3f,%.3f,%.3f,%.0f,%zu\n", n, res, method, rays,
                  t.setup_ms, t.touch_ms, t.cold_ms, t.insert_ms, t.insert_cpu_ms, rate(rays, t.insert_ms), t.memory_bytes);
    report.csv += buf;
  };
  csv("semmap VoxelOccupancyMap", c.semmap.t);
  csv("OctoMap OcTree discretize=false", c.octo.t);
  csv("OctoMap OcTree discretize=true", c.octo_disc.t);
  c.octo.tree.reset();  // free the maps before the next configuration
  c.octo_disc.tree.reset();
  c.semmap.map.reset();
  return c;
}

void pin_to_one_cpu(Report& report) {
  const std::optional<int> cpu = semmap::bench::pin_to_current_cpu();
  if (!cpu) {
    std::fprintf(stderr, "sched_setaffinity failed; running single-threaded without pinning\n");
    report.print("(not pinned: sched_setaffinity failed; single-threaded)\n\n");
  } else {
    report.print("Pinned to CPU %d (sched_setaffinity); semmap and OctoMap both run on one thread.\n", *cpu);
  }
}

std::string loadavg() {
  std::ifstream f("/proc/loadavg");
  std::string a, b, c;
  f >> a >> b >> c;
  return a + " " + b + " " + c;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semmap VoxelOccupancyMap::insert_scan beside OctoMap OcTree::insertPointCloud"};
  bool quick = false;
  std::string out_dir;
  std::size_t keyframes = 20;
  int repeat = 1;
  app.add_flag("--quick", quick, "fewer keyframes (under 30 s)");
  app.add_option("--out", out_dir, "write occupancy_bench.md and occupancy_bench.csv here");
  app.add_option("--keyframes", keyframes, "keyframes of the coop_like route (one per 10 scans, ~1 m)")
      ->check(CLI::Range(std::size_t{1}, std::size_t{5000}));
  app.add_option("--repeat", repeat, "best of N timings per figure")->check(CLI::Range(1, 100));
  CLI11_PARSE(app, argc, argv);
  if (quick) keyframes = std::min<std::size_t>(keyframes, 3);

  Report report;
  const Stopwatch total;
  pin_to_one_cpu(report);
  std::fprintf(stderr, "simulating %zu keyframes of coop_like\n", keyframes);
  const Keyframes k = simulate(keyframes);
  const std::size_t n_all = k.clouds.size();
  std::size_t points = 0;
  for (const auto& c : k.clouds) points += c.size();
  {
    const octomap::OcTree probe(0.1);
    report.print("Load average at start: %s. OctoMap %s, OcTree(res) defaults: prob hit %.3f, miss %.3f, clamping "
                 "%.4f / %.4f, occupancy threshold %.2f; semmap SensorModelOptions: %.3f, %.3f, %.4f / %.4f (> 0 "
                 "log-odds occupied). Max range %.0f m for both.\n\n",
                 loadavg().c_str(), OCTOMAP_VERSION_STRING, probe.getProbHit(), probe.getProbMiss(),
                 probe.getClampingThresMin(), probe.getClampingThresMax(), probe.getOccupancyThres(),
                 occupancy::SensorModelOptions{}.p_hit, occupancy::SensorModelOptions{}.p_miss,
                 occupancy::SensorModelOptions{}.p_clamp_min, occupancy::SensorModelOptions{}.p_clamp_max, kMaxRange_m);
  }
  report.print("Scans: coop_like with people, 16 rings x 900 beams, a keyframe every 10th scan at its true pose, "
               "voxel_filter(crop_range(scan, 0.5, 60), 0.05): %zu keyframes over %.0f m, %.0f points (rays) per "
               "keyframe (simulated in %.1f s, not timed).\n\n",
               n_all, k.path_m, static_cast<double>(points) / static_cast<double>(n_all), k.simulate_s);

  // Configurations: growth with the number of rays at 0.1 m, growth with resolution on all keyframes.
  std::vector<std::size_t> counts;
  for (std::size_t n : {n_all / 4, n_all / 2, n_all}) {
    if (n > 0 && (counts.empty() || counts.back() != n)) counts.push_back(n);
  }
  const std::vector<double> resolutions = {0.2, 0.1, 0.05};
  std::fprintf(stderr, "measuring (best of %d)\n", repeat);
  std::vector<Config> by_count, by_res;
  for (std::size_t n : counts) {
    if (n == n_all) continue;
    by_count.push_back(measure(k, n, 0.1, repeat, false, report));
  }
  for (double res : resolutions) by_res.push_back(measure(k, n_all, res, repeat, true, report));
  by_count.push_back(by_res[1]);
  // Sensitivity: semmap's grid stops at 6 m above the floor and cuts the rays there; OctoMap has
  // no bounds and traces them on. The same keyframes into a grid up to 11 m (above the 10 m walls)
  // cut no ray by height.
  std::fprintf(stderr, "  semmap, grid to 11 m\n");
  const SemmapRun tall = run_semmap(k, n_all, 0.1, 11.0, repeat);

  const Config& main = by_res[1];
  const std::size_t rays = main.semmap.stats.rays;
  std::size_t beyond_range = 0;  // rays longer than max range (cut there by both)
  for (std::size_t i = 0; i < n_all; ++i) {
    for (const Eigen::Vector3f& p : k.clouds[i].points) beyond_range += (p.cast<double>() - k.clouds[i].sensor_origin).norm() > kMaxRange_m;
  }
  const std::size_t cut_by_grid = main.semmap.stats.cut_rays - std::min(main.semmap.stats.cut_rays, beyond_range);

  report.print("## Insertion at 0.1 m, %zu keyframes, %zu rays\n\n", n_all, rays);
  report.print("| method | construct ms | page-in ms | cold: construct + insert ms | insert ms (wall) | insert ms (CPU) | rays/s | ns/ray | memory | time / semmap's |\n");
  report.print("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  auto row = [&](const char* name, const Timed& t, std::size_t r, bool octo) {
    char touch[32] = "-";
    if (!octo) std::snprintf(touch, sizeof touch, "%.1f", t.touch_ms);
    report.print("| %s | %.1f | %s | %.1f | %.1f | %.1f | %s | %.0f | %s | %.2fx |\n", name, t.setup_ms, touch,
                 octo ? t.setup_ms + t.insert_ms : t.cold_ms, t.insert_ms, t.insert_cpu_ms, mrays(r, t.insert_ms).c_str(),
                 1e6 * t.insert_ms / static_cast<double>(r), mib(t.memory_bytes).c_str(), t.insert_ms / main.semmap.t.insert_ms);
  };
  row("semmap VoxelOccupancyMap::insert_scan", main.semmap.t, rays, false);
  row("semmap, grid to 11 m instead of 6 m (no ray cut by height)", tall.t, tall.stats.rays, false);
  row("OctoMap OcTree::insertPointCloud, discretize=false", main.octo.t, rays, true);
  row("OctoMap OcTree::insertPointCloud, discretize=true", main.octo_disc.t, rays, true);
  report.print("\nsemmap rays/s / OctoMap rays/s: %.2fx (discretize=false), %.2fx (discretize=true); by CPU time %.2fx and "
               "%.2fx; against semmap's cold figure (construct + insert into fresh memory) %.2fx and %.2fx. Page-in: %.1f "
               "ms per MiB. semmap grid %d x %d "
               "x %d voxels (%zu). Of the rays, %.1f %% are longer than 30 m (both cut them there), %.1f %% leave "
               "semmap's 6 m grid and are cut there (OctoMap traces them on; the 11 m row shows what that saves). "
               "semmap updated %.0f voxels per ray (distinct per scan).\n\n",
               main.octo.t.insert_ms / main.semmap.t.insert_ms, main.octo_disc.t.insert_ms / main.semmap.t.insert_ms,
               main.octo.t.insert_cpu_ms / main.semmap.t.insert_cpu_ms,
               main.octo_disc.t.insert_cpu_ms / main.semmap.t.insert_cpu_ms,
               (main.octo.t.setup_ms + main.octo.t.insert_ms) / main.semmap.t.cold_ms,
               (main.octo_disc.t.setup_ms + main.octo_disc.t.insert_ms) / main.semmap.t.cold_ms,
               main.semmap.t.touch_ms / (static_cast<double>(main.semmap.t.memory_bytes) / (1024.0 * 1024.0)),
               main.semmap.size.x(), main.semmap.size.y(), main.semmap.size.z(), main.semmap.voxels,
               100.0 * static_cast<double>(beyond_range) / static_cast<double>(rays),
               100.0 * static_cast<double>(cut_by_grid) / static_cast<double>(rays),
               static_cast<double>(main.semmap.stats.voxels_hit + main.semmap.stats.voxels_missed) / static_cast<double>(rays));

  report.print("## Cost against the number of rays (0.1 m; the grid sized for the keyframes inserted)\n\n");
  report.print("| keyframes | rays | semmap grid | semmap construct + page-in ms | semmap cold ms | semmap insert ms | semmap ns/ray | OctoMap ms | OctoMap ns/ray | OctoMap memory | OctoMap disc. ms | disc. ns/ray | semmap speed-up (disc.) |\n");
  report.print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Config& c : by_count) {
    const auto r = static_cast<double>(c.semmap.stats.rays);
    report.print("| %zu | %zu | %s | %.1f | %.1f | %.1f | %.0f | %.1f | %.0f | %s | %.1f | %.0f | %.2fx (%.2fx) |\n", c.keyframes,
                 c.semmap.stats.rays, mib(c.semmap.t.memory_bytes).c_str(), c.semmap.t.setup_ms + c.semmap.t.touch_ms,
                 c.semmap.t.cold_ms, c.semmap.t.insert_ms,
                 1e6 * c.semmap.t.insert_ms / r, c.octo.t.insert_ms, 1e6 * c.octo.t.insert_ms / r,
                 mib(c.octo.t.memory_bytes).c_str(), c.octo_disc.t.insert_ms, 1e6 * c.octo_disc.t.insert_ms / r,
                 c.octo.t.insert_ms / c.semmap.t.insert_ms, c.octo_disc.t.insert_ms / c.semmap.t.insert_ms);
  }

  report.print("\n## Cost against resolution (%zu keyframes, %zu rays)\n\n", n_all, rays);
  report.print("| resolution m | voxel updates per ray | semmap grid voxels | semmap memory | semmap construct + page-in ms | semmap cold ms | semmap insert ms | semmap rays/s | OctoMap ms | OctoMap rays/s | OctoMap memory (memoryUsage) | OctoMap disc. ms | disc. rays/s | disc. memory | semmap speed-up (disc.) |\n");
  report.print("|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Config& c : by_res) {
    report.print("| %.2f | %.1f | %zu | %s | %.1f | %.1f | %.1f | %s | %.1f | %s | %s | %.1f | %s | %s | %.2fx (%.2fx) |\n", c.res,
                 static_cast<double>(c.semmap.stats.voxels_hit + c.semmap.stats.voxels_missed) / static_cast<double>(rays),
                 c.semmap.voxels, mib(c.semmap.t.memory_bytes).c_str(), c.semmap.t.setup_ms + c.semmap.t.touch_ms,
                 c.semmap.t.cold_ms, c.semmap.t.insert_ms,
                 mrays(rays, c.semmap.t.insert_ms).c_str(), c.octo.t.insert_ms, mrays(rays, c.octo.t.insert_ms).c_str(),
                 mib(c.octo.t.memory_bytes).c_str(), c.octo_disc.t.insert_ms,
                 mrays(rays, c.octo_disc.t.insert_ms).c_str(), mib(c.octo_disc.t.memory_bytes).c_str(),
                 c.octo.t.insert_ms / c.semmap.t.insert_ms, c.octo_disc.t.insert_ms / c.semmap.t.insert_ms);
  }
  auto growth = [&](auto get) {
    const double a = get(by_res.front()), b = get(by_res.back());
    return std::log(b / a) / std::log(by_res.front().res / by_res.back().res);
  };
  report.print("\nGrowth from %.2f to %.2f m, as the exponent k of cost ~ (1/res)^k: semmap insert %.2f, semmap cold (construct + "
               "insert) %.2f, page-in %.2f, semmap memory %.2f; OctoMap insert %.2f, memory %.2f; OctoMap discretize insert "
               "%.2f.\n\n",
               by_res.front().res, by_res.back().res, growth([](const Config& c) { return c.semmap.t.insert_ms; }),
               growth([](const Config& c) { return c.semmap.t.cold_ms; }),
               growth([](const Config& c) { return c.semmap.t.touch_ms; }),
               growth([](const Config& c) { return static_cast<double>(c.semmap.t.memory_bytes); }),
               growth([](const Config& c) { return c.octo.t.insert_ms; }),
               growth([](const Config& c) { return static_cast<double>(c.octo.t.memory_bytes); }),
               growth([](const Config& c) { return c.octo_disc.t.insert_ms; }));

  report.print("## Agreement of the occupancy decisions (%zu keyframes, voxels both maps observed)\n\n", n_all);
  report.print("| resolution m | OctoMap mode | voxels both observed | agree | semmap occupied, OctoMap free | semmap free, OctoMap occupied | occupied IoU | observed by semmap only | by OctoMap only (in the grid) | OctoMap outside the grid |\n");
  report.print("|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  for (const Config& c : by_res) {
    for (int disc = 0; disc < 2; ++disc) {
      const Agreement& a = disc ? c.agree_disc : c.agree;
      report.print("| %.2f | discretize=%s | %zu | %.2f %% | %zu | %zu | %.3f | %zu | %zu | %zu |\n", c.res,
                   disc ? "true" : "false", a.both, 100.0 * a.share(), a.semmap_occ_octo_free, a.semmap_free_octo_occ,
                   a.occupied_iou(), a.semmap_only, a.octo_only, a.octo_outside);
      char buf[256];
      std::snprintf(buf, sizeof buf, "agreement,%zu,%.3f,%s,%zu,,,,,,%.6f,\n", c.keyframes, c.res,
                    disc ? "discretize=true" : "discretize=false", a.both, a.share());
      report.csv += buf;
    }
  }
  report.print("\n(Occupied IoU: voxels both call occupied / voxels either calls occupied, among those both observed.)\n");
  std::fprintf(stderr, "total %.1f s\n", total.wall() / 1000.0);
  if (!out_dir.empty()) {
    std::filesystem::create_directories(out_dir);
    std::ofstream(out_dir + "/occupancy_bench.md") << report.md;
    std::ofstream(out_dir + "/occupancy_bench.csv") << report.csv;
    std::fprintf(stderr, "wrote %s/occupancy_bench.md and .csv\n", out_dir.c_str());
  }
  return 0;
}
