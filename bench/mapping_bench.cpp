// Lidar odometry and offline mapping on the simulated warehouses (config/worlds), printed as
// markdown tables.
//
// 1. Odometry throughput on one core: ~300 VLP-16-like scans (16 rings x 1800, lidar.azimuth_step_deg
//    0.2) of the coop_like route with people, simulated first and kept in memory (the simulator is not
//    timed). The process is pinned to one CPU (sched_setaffinity) and everything runs on one thread.
//    semmap's LidarOdometry::process beside PCL's NormalDistributionsTransform used as scan-to-scan
//    odometry (pcl::VoxelGrid 0.2 m on each scan, resolution 1.0, step 0.1, eps 0.01, 35 iterations,
//    initial guess = the previous relative motion), both chained from the first scan (a row with eps
//    1e-4 follows, to show the drift is not PCL's stopping rule); ATE after a
//    rigid (Umeyama) alignment to the truth. A per-stage breakdown of semmap's odometry follows,
//    measured by replaying its stages with the public API on the same scans.
// 2. OfflineMapper with and without loop closure on coop_like, orkla_like and two_halls (people on,
//    wheel odometry as the prior), beside the wheel odometry's own ATE.
//
// Options: --quick (fewer scans), --out DIR (a map PNG per world and mode), --duration S (mapping
// stage, per world; 0 = the whole route, the default), --azimuth DEG (mapping stage; default 0.4:
// the whole routes at 0.2 deg take ~8 min in all, at 0.4 deg ~4 min), --scans N (throughput stage;
// default 300).

#include <sched.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

// PCL's NDT template (JacobiSVD inside it) trips GCC 12's -Wmaybe-uninitialized: a false positive
// in third-party headers, silenced for this benchmark only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <pcl/filters/voxel_grid.h>
#include <pcl/point_types.h>
#include <pcl/registration/ndt.h>

#include "pin_cpu.hpp"
#include "timing.hpp"
#include "semmap/core/cloud_filters.hpp"
#include "semmap/mapping/map_render.hpp"
#include "semmap/mapping/offline_mapper.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"
#include "semmap/odometry/lidar_odometry.hpp"
#include "semmap/registration/d2d_registration.hpp"
#include "semmap/registration/ndt_grid.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace {

using namespace semmap;
using Cloud = pcl::PointCloud<pcl::PointXYZ>;
using bench::Clock;
using bench::ms_since;
using bench::Timing;
constexpr double kPi = 3.14159265358979323846;

struct SimulatedRun {
  std::vector<mapping::ScanInput> scans;
  Trajectory truth;
  Trajectory wheel;
  double path_m = 0.0;
  double mean_points = 0.0;
};

SimulatedRun simulate(const std::string& world_name, double duration_s, double azimuth_step_deg,
                      std::size_t max_scans) {
  const sim::BuiltWorld world =
      sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + world_name + ".yaml"));
  sim::SimulationOptions options;
  options.duration_s = duration_s;
  options.lidar.azimuth_step_deg = azimuth_step_deg;
  options.people = true;
  sim::Simulation simulation(world, options);
  const std::size_t n = std::min(simulation.step_count(), max_scans);
  SimulatedRun run;
  double points = 0.0;
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < n; ++i) {
    sim::RobotFrame frame = simulation.step(i).front();
    frame.scan.stamp_ns = frame.stamp_ns;
    if (!run.truth.empty()) {
      run.path_m += (frame.T_map_sensor.translation() - run.truth.back().T_frame_body.translation()).norm();
    }
    run.truth.push_back({frame.stamp_ns, frame.T_map_sensor});
    run.wheel.push_back({frame.stamp_ns, frame.T_odom_sensor});
    points += static_cast<double>(frame.scan.size());
    run.scans.push_back({std::move(frame.scan), frame.T_odom_sensor});
    if ((i + 1) % 500 == 0) std::fprintf(stderr, "  simulated %zu / %zu scans of %s\n", i + 1, n, world_name.c_str());
  }
  run.mean_points = n > 0 ? points / static_cast<double>(n) : 0.0;
  std::fprintf(stderr, "simulated %s: %zu scans, %.0f m, %.0f points/scan, %.1f s\n", world_name.c_str(), n,
               run.path_m, run.mean_points, ms_since(t0) / 1000.0);
  return run;
}

struct OdometryRun {
  Timing timing;
  Trajectory poses;
  std::size_t keyframes = 0;
  std::size_t not_registered = 0;
  double mean_points = 0.0;  // after filtering
  std::vector<odometry::OdometryStep> steps;
};

OdometryRun run_semmap(const SimulatedRun& run, bool wheel_prior) {
  odometry::LidarOdometry odo{odometry::LidarOdometryOptions{}};
  OdometryRun out;
  out.timing.ms.reserve(run.scans.size());
  double points = 0.0;
  for (const auto& s : run.scans) {
    const auto t0 = Clock::now();
    odometry::OdometryStep step =
        odo.process(s.scan, wheel_prior ? s.wheel_T_odom_sensor : std::optional<Eigen::Isometry3d>{});
    out.timing.ms.push_back(ms_since(t0));
    out.poses.push_back({s.scan.stamp_ns, step.T_odom_sensor});
    out.not_registered += !step.registered;
    points += static_cast<double>(step.points);
    step.keyframe.reset();  // the clouds are not needed
    out.steps.push_back(std::move(step));
  }
  out.not_registered -= 1;  // the first scan is never registered
  out.keyframes = odo.keyframe_count();
  out.mean_points = points / static_cast<double>(run.scans.size());
  return out;
}

Cloud::Ptr to_pcl(const PointCloud& c) {
  Cloud::Ptr out(new Cloud);
  out->points.reserve(c.size());
  for (const auto& p : c.points) out->points.emplace_back(p.x(), p.y(), p.z());
  out->width = static_cast<std::uint32_t>(out->points.size());
  out->height = 1;
  out->is_dense = true;
  return out;
}

// PCL NDT as scan-to-scan odometry, chaining T_previous_current; guess = the previous relative motion.
OdometryRun run_pcl(const std::vector<Cloud::Ptr>& clouds, const SimulatedRun& run, double epsilon) {
  OdometryRun out;
  Eigen::Matrix4f pose = Eigen::Matrix4f::Identity();
  Eigen::Matrix4f last_motion = Eigen::Matrix4f::Identity();
  Cloud::Ptr previous;
  double points = 0.0;
  for (std::size_t i = 0; i < clouds.size(); ++i) {
    const auto t0 = Clock::now();
    Cloud::Ptr filtered(new Cloud);
    pcl::VoxelGrid<pcl::PointXYZ> vg;
    vg.setLeafSize(0.2f, 0.2f, 0.2f);
    vg.setInputCloud(clouds[i]);
    vg.filter(*filtered);
    if (previous) {
      pcl::NormalDistributionsTransform<pcl::PointXYZ, pcl::PointXYZ> ndt;
      ndt.setResolution(1.0f);
      ndt.setStepSize(0.1);
      ndt.setTransformationEpsilon(epsilon);
      ndt.setMaximumIterations(35);
      ndt.setInputTarget(previous);
      ndt.setInputSource(filtered);
      Cloud aligned;
      ndt.align(aligned, last_motion);
      Eigen::Matrix4f motion = ndt.getFinalTransformation();
      if (!ndt.hasConverged() || !motion.allFinite()) {
        ++out.not_registered;
        motion = last_motion;
      }
      last_motion = motion;
      pose = pose * motion;
    }
    out.timing.ms.push_back(ms_since(t0));
    Eigen::Isometry3d T;
    T.matrix() = pose.cast<double>();
    T.linear() = Eigen::Quaterniond(T.linear()).normalized().toRotationMatrix();
    out.poses.push_back({run.scans[i].scan.stamp_ns, T});
    points += static_cast<double>(filtered->size());
    previous = filtered;
  }
  out.mean_points = points / static_cast<double>(clouds.size());
  return out;
}

// semmap's odometry stages replayed with the public API on the same scans, following the poses and
// keyframe decisions of a LidarOdometry run (same steps as LidarOdometry::process).
struct StageBreakdown {
  Timing crop_voxel, scan_grids, registration, map_rebuild;
  std::size_t rebuilds = 0;
};

StageBreakdown breakdown(const SimulatedRun& run, const OdometryRun& semmap_run) {
  const odometry::LidarOdometryOptions o;
  std::vector<NdtGridOptions> grid_options;
  for (double r : o.registration.resolutions_m) grid_options.push_back(grid_options_for(o.registration, r));
  StageBreakdown b;
  std::vector<PointCloud> local;
  std::vector<NdtGrid> map_grids;
  Eigen::Isometry3d T_keyframe = Eigen::Isometry3d::Identity();
  for (std::size_t i = 0; i < run.scans.size(); ++i) {
    auto t0 = Clock::now();
    PointCloud scan = crop_range(run.scans[i].scan, o.min_range_m, o.max_range_m);
    scan = voxel_filter(scan, o.voxel_m);
    b.crop_voxel.ms.push_back(ms_since(t0));
    const odometry::OdometryStep& step = semmap_run.steps[i];
    if (i > 0 && !scan.empty()) {
      t0 = Clock::now();
      std::vector<NdtGrid> grids;
      for (const auto& go : grid_options) grids.emplace_back(scan, go);
      b.scan_grids.ms.push_back(ms_since(t0));
      // Constant-velocity prediction from the run's poses, the soft prior as in process().
      Eigen::Isometry3d predicted = semmap_run.poses[i - 1].T_frame_body;
      if (i > 1) predicted = predicted * (semmap_run.poses[i - 2].T_frame_body.inverse() * predicted);
      predicted.linear() = Eigen::Quaterniond(predicted.linear()).normalized().toRotationMatrix();
      RegistrationPrior prior;
      prior.T_target_source = predicted;
      prior.covariance.setZero();
      prior.covariance.diagonal().head<3>().setConstant(o.prior_sigma_translation_m * o.prior_sigma_translation_m);
      prior.covariance.diagonal().tail<3>().setConstant(o.prior_sigma_rotation_rad * o.prior_sigma_rotation_rad);
      t0 = Clock::now();
      const RegistrationResult r = register_d2d(grids, map_grids, predicted, o.registration, prior);
      b.registration.ms.push_back(ms_since(t0));
      (void)r;
    }
    // Keyframes by the same rule as process(), on the run's poses.
    const Eigen::Isometry3d T_ks = T_keyframe.inverse() * step.T_odom_sensor;
    const bool is_keyframe = i == 0 || (step.registered && (T_ks.translation().norm() > o.keyframe_translation_m ||
                                                            Eigen::AngleAxisd(T_ks.linear()).angle() >
                                                                o.keyframe_rotation_rad));
    if (is_keyframe) {
      T_keyframe = step.T_odom_sensor;
      t0 = Clock::now();
      local.push_back(transformed(scan, step.T_odom_sensor, "odom"));
      if (local.size() > static_cast<std::size_t>(o.local_map_keyframes)) local.erase(local.begin());
      PointCloud map;
      map.frame_id = "odom";
      for (const auto& c : local) append(map, c);
      map_grids.clear();
      for (const auto& go : grid_options) map_grids.emplace_back(map, go);
      b.map_rebuild.ms.push_back(ms_since(t0));
      ++b.rebuilds;
    }
  }
  return b;
}

void pin_to_one_cpu() {
  const std::optional<int> cpu = semmap::bench::pin_to_current_cpu();
  if (!cpu) {
    std::fprintf(stderr, "sched_setaffinity failed; running single-threaded without pinning\n");
    std::printf("(not pinned: sched_setaffinity failed; single-threaded)\n");
  } else {
    std::printf("Pinned to CPU %d (sched_setaffinity); semmap and PCL both run on one thread.\n\n", *cpu);
  }
}

void throughput_stage(std::size_t scans) {
  std::fprintf(stderr, "stage 1: simulating %zu VLP-16-like scans of coop_like\n", scans);
  const SimulatedRun run = simulate("coop_like", 0.0, 0.2, scans);
  std::vector<Cloud::Ptr> clouds;
  clouds.reserve(run.scans.size());
  for (const auto& s : run.scans) clouds.push_back(to_pcl(s.scan));

  std::fprintf(stderr, "stage 1: semmap odometry (constant velocity)\n");
  const OdometryRun cv = run_semmap(run, false);
  std::fprintf(stderr, "stage 1: semmap odometry (wheel prior)\n");
  const OdometryRun wheel = run_semmap(run, true);
  std::fprintf(stderr, "stage 1: PCL NDT scan-to-scan\n");
  const OdometryRun pcl_run = run_pcl(clouds, run, 0.01);
  std::fprintf(stderr, "stage 1: PCL NDT scan-to-scan, eps 1e-4\n");
  const OdometryRun pcl_fine = run_pcl(clouds, run, 1e-4);
  std::fprintf(stderr, "stage 1: semmap stage breakdown\n");
  const StageBreakdown b = breakdown(run, cv);

  std::printf("## Odometry throughput on one core (coop_like, %zu scans, %.0f m, 16 rings x 1800, %.0f points/scan, people on)\n\n",
              run.scans.size(), run.path_m, run.mean_points);
  std::printf("| method | scans/s | mean ms | p95 ms | max ms | points/scan after filter | keyframes | not registered | ATE rmse m | ATE max m | RPE 1 m trans mean m | RPE 1 m rot mean deg |\n");
  std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  auto row = [&](const char* name, const OdometryRun& r, bool has_keyframes) {
    const auto ate = mapping::absolute_trajectory_error(r.poses, run.truth);
    const auto rpe = mapping::relative_pose_error(r.poses, run.truth, 1.0);
    std::printf("| %s | %.1f | %.1f | %.1f | %.1f | %.0f | %s | %zu | %.3f | %.3f | %.3f | %.2f |\n", name, r.timing.rate(),
                r.timing.mean(), r.timing.percentile(0.95), r.timing.max(), r.mean_points,
                has_keyframes ? std::to_string(r.keyframes).c_str() : "-", r.not_registered, ate.translation_m.rmse,
                ate.translation_m.max, rpe.translation_m.mean, rpe.rotation_deg.mean);
  };
  row("semmap LidarOdometry, constant velocity", cv, true);
  row("semmap LidarOdometry, wheel prior", wheel, true);
  row("PCL NDT scan-to-scan (VoxelGrid 0.2, res 1.0, step 0.1, eps 0.01, 35 it)", pcl_run, false);
  row("PCL NDT scan-to-scan, same but eps 1e-4", pcl_fine, false);
  {
    const auto ate = mapping::absolute_trajectory_error(run.wheel, run.truth);
    const auto rpe = mapping::relative_pose_error(run.wheel, run.truth, 1.0);
    std::printf("| wheel odometry (simulated) | - | - | - | - | - | - | - | %.3f | %.3f | %.3f | %.2f |\n",
                ate.translation_m.rmse, ate.translation_m.max, rpe.translation_m.mean, rpe.rotation_deg.mean);
  }
  std::printf("\nsemmap (constant velocity) / PCL scans/s: %.2fx; issue target >= 20 scans/s on one core: %s\n\n",
              cv.timing.rate() / pcl_run.timing.rate(), cv.timing.rate() >= 20.0 ? "met" : "NOT met");

  std::printf("semmap odometry stages, replayed with the public API (constant velocity; ms):\n\n");
  std::printf("| stage | calls | mean ms | p95 ms | total ms per scan |\n|---|---:|---:|---:|---:|\n");
  const double n = static_cast<double>(run.scans.size());
  auto srow = [&](const char* name, const Timing& t) {
    std::printf("| %s | %zu | %.2f | %.2f | %.2f |\n", name, t.ms.size(), t.mean(), t.percentile(0.95), t.total() / n);
  };
  srow("crop + voxel filter 0.2 m", b.crop_voxel);
  srow("scan NDT grids (2.0/1.0/0.5 m)", b.scan_grids);
  srow("D2D registration vs local map", b.registration);
  srow("local-map rebuild (keyframes)", b.map_rebuild);
  std::printf("| sum | | | | %.2f |\n\n",
              (b.crop_voxel.total() + b.scan_grids.total() + b.registration.total() + b.map_rebuild.total()) / n);
}

void mapping_stage(double duration_s, double azimuth_deg, const std::string& out_dir, bool quick) {
  const char* worlds[] = {"coop_like", "orkla_like", "two_halls"};
  const std::string lidar_note =
      azimuth_deg != 0.2 ? " (16 rings x " + std::to_string(std::lround(360.0 / azimuth_deg)) +
                               ", not the default 0.2, to keep the whole bench near 4 min)"
                         : std::string();
  std::printf("## Mapping with and without loop closure (people on, wheel odometry as the prior; lidar.azimuth_step_deg %.1f%s, %s)\n\n",
              azimuth_deg, lidar_note.c_str(),
              duration_s > 0 ? ("first " + std::to_string(static_cast<int>(duration_s)) + " s of each route").c_str()
                             : "whole route");
  std::printf("| world | run | scans | path m | keyframes | loops accepted/tried | ATE rmse m | ATE max m | RPE 10 m trans mean m | RPE 10 m rot mean deg | time s |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::fflush(stdout);
  for (const char* world : worlds) {
    std::fprintf(stderr, "stage 2: simulating %s\n", world);
    const SimulatedRun run = simulate(world, duration_s, azimuth_deg, quick ? 600 : static_cast<std::size_t>(-1));
    const auto wheel_ate = mapping::absolute_trajectory_error(run.wheel, run.truth);
    const auto wheel_rpe = mapping::relative_pose_error(run.wheel, run.truth, 10.0);
    std::printf("| %s | wheel odometry | %zu | %.0f | - | - | %.3f | %.3f | %.3f | %.2f | - |\n", world, run.scans.size(),
                run.path_m, wheel_ate.translation_m.rmse, wheel_ate.translation_m.max, wheel_rpe.translation_m.mean,
                wheel_rpe.rotation_deg.mean);
    for (bool loops : {false, true}) {
      std::fprintf(stderr, "stage 2: mapping %s, loop closure %s\n", world, loops ? "on" : "off");
      mapping::MappingOptions options;
      options.graph.loop_closure.enabled = loops;
      const auto t0 = Clock::now();
      mapping::OfflineMapper mapper(options);
      for (std::size_t i = 0; i < run.scans.size(); ++i) {
        mapper.add(run.scans[i]);
        if ((i + 1) % 1000 == 0) std::fprintf(stderr, "  %zu / %zu scans\n", i + 1, run.scans.size());
      }
      const mapping::MappingResult result = mapper.finish();
      const double seconds = ms_since(t0) / 1000.0;
      const auto ate = mapping::absolute_trajectory_error(result.scan_poses, run.truth);
      const auto rpe = mapping::relative_pose_error(result.scan_poses, run.truth, 10.0);
      std::printf("| %s | loop closure %s | %zu | %.0f | %zu | %zu/%zu | %.3f | %.3f | %.3f | %.2f | %.1f |\n", world,
                  loops ? "on" : "off", result.scans, run.path_m, result.keyframe_poses.size(), result.loop_closures,
                  result.loop_closure_attempts.size(), ate.translation_m.rmse, ate.translation_m.max,
                  rpe.translation_m.mean, rpe.rotation_deg.mean, seconds);
      std::fflush(stdout);
      if (!out_dir.empty()) {
        std::vector<mapping::LoopLine> lines;
        for (const auto& a : result.loop_closure_attempts) {
          if (!a.accepted) continue;
          lines.push_back({result.keyframe_poses[a.old_keyframe].T_frame_body.translation(),
                           result.keyframe_poses[a.new_keyframe].T_frame_body.translation()});
        }
        const std::string path = out_dir + "/" + world + (loops ? "_loops.png" : "_no_loops.png");
        mapping::write_map_png(path, result.map, result.scan_poses, result.keyframe_poses, lines);
        std::fprintf(stderr, "wrote %s\n", path.c_str());
      }
    }
  }
  std::printf("\n");
}

}  // namespace

int main(int argc, char** argv) {
  bool quick = false;
  std::string out_dir;
  double duration_s = 0.0;
  double azimuth_deg = 0.4;
  std::size_t scans = 300;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--quick") {
      quick = true;
    } else if (a == "--out") {
      out_dir = value();
    } else if (a == "--duration") {
      duration_s = std::atof(value());
    } else if (a == "--azimuth") {
      azimuth_deg = std::atof(value());
    } else if (a == "--scans") {
      scans = static_cast<std::size_t>(std::atol(value()));
    } else {
      std::fprintf(stderr,
                   "usage: mapping_bench [--quick] [--out DIR] [--duration S (0: whole route)] [--azimuth DEG] [--scans N]\n");
      return 2;
    }
  }
  if (quick) {
    scans = std::min<std::size_t>(scans, 100);
    if (duration_s == 0.0 || duration_s > 60.0) duration_s = 60.0;
  }
  if (!out_dir.empty()) std::filesystem::create_directories(out_dir);
  pin_to_one_cpu();
  const auto t0 = Clock::now();
  throughput_stage(std::max<std::size_t>(scans, 3));
  mapping_stage(duration_s, azimuth_deg, out_dir, quick);
  std::fprintf(stderr, "total %.1f s\n", ms_since(t0) / 1000.0);
  return 0;
}

#pragma GCC diagnostic pop
