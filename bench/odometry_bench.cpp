// Lidar odometry on one core on every shipped world (config/worlds, the tuning set) and every
// evaluation world (config/worlds/eval, never used to choose a parameter), beside KISS-ICP.
//
// Each world's route (its first --duration seconds) is simulated first with the default VLP-16-like
// lidar (16 x 1800 beams) and people walking, and kept in memory; the simulator is not timed. Then,
// on the same scans, one after the other on one pinned CPU:
//   - semmap LidarOdometry with the wheel-odometry prior (how the robots run it),
//   - semmap LidarOdometry with constant velocity (no prior from outside, as KISS-ICP),
//   - KISS-ICP's C++ pipeline (kiss_icp::pipeline::KissICP) with its defaults: max_range 100 m,
//     min_range 0, voxel_size max_range / 100 = 1 m, adaptive threshold, 20 points per voxel; deskew
//     off (the simulated scans have no motion distortion and semmap does not deskew); one thread
//     (max_num_threads 1 sets TBB's global_control). Built only when configured with the peer
//     (bench/peers/kiss_icp.sh); otherwise the rows say it was skipped.
// The methods take turns scan by scan (scan i goes through every method before scan i + 1), so that
// the shared machine's changing load hits them alike. Times are the odometry call alone (semmap: crop, voxel filter, registration, local map; KISS-ICP:
// RegisterFrame). Converting a scan to KISS-ICP's std::vector<Eigen::Vector3d> is not timed.
// ATE rmse after a rigid (Umeyama) alignment to the truth, RPE over 1 m and 10 m of path.
//
// Options: --duration S (seconds of each route; default 120; 0 = whole route), --worlds a,b (names
// under config/worlds, e.g. eval/eval_cross_aisles, or world files ending in .yaml), --no-peer, --no-cv, --out DIR (each run's
// trajectory and the truth as TUM files), and for exploring semmap's options --set key=value
// (repeatable; keys in apply_setting below).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>
#include <utility>
#include <optional>
#include <sstream>
#include <string>
#include <string_view>
#include <vector>

#if defined(SEMMAP_WITH_KISS_ICP)
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wshadow"
#pragma GCC diagnostic ignored "-Wconversion"
#pragma GCC diagnostic ignored "-Wsign-conversion"
#pragma GCC diagnostic ignored "-Wold-style-cast"
#pragma GCC diagnostic ignored "-Wuseless-cast"
#pragma GCC diagnostic ignored "-Wpedantic"
#include <kiss_icp/pipeline/KissICP.hpp>
#pragma GCC diagnostic pop
#endif

#include "pin_cpu.hpp"
#include "timing.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"
#include "semmap/odometry/lidar_odometry.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace {

using namespace semmap;
using bench::Clock;
using bench::ms_since;
using bench::Timing;

struct SimulatedRun {
  std::vector<PointCloud> scans;  // sensor frame
  Trajectory truth;               // T_map_sensor
  Trajectory wheel;               // T_odom_sensor of the simulated wheel odometry
  double path_m = 0.0;
  double turned_deg = 0.0;
  double mean_points = 0.0;
};

// A name under config/worlds (without .yaml), or the path of a world file (ending in .yaml), e.g. one
// written by `semmap generate-world`.
std::string world_file(const std::string& world) {
  if (world.size() > 5 && world.compare(world.size() - 5, 5, ".yaml") == 0) return world;
  return std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + world + ".yaml";
}

// The table's name of a world: a world file's stem, or the name under config/worlds.
std::string world_label(const std::string& world) {
  if (world_file(world) != world) return world;
  return std::filesystem::path(world).stem().string();
}

SimulatedRun simulate(const std::string& world_name, double duration_s) {
  const sim::BuiltWorld world = sim::build_world(sim::read_world(world_file(world_name)));
  sim::SimulationOptions options;
  options.duration_s = duration_s;
  options.people = true;
  sim::Simulation simulation(world, options);
  SimulatedRun run;
  double points = 0.0;
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    sim::RobotFrame frame = simulation.step(i).front();
    frame.scan.stamp_ns = frame.stamp_ns;
    if (!run.truth.empty()) {
      const Eigen::Isometry3d& last = run.truth.back().T_frame_body;
      run.path_m += (frame.T_map_sensor.translation() - last.translation()).norm();
      run.turned_deg += Eigen::AngleAxisd(last.linear().transpose() * frame.T_map_sensor.linear()).angle() * 180.0 / M_PI;
    }
    run.truth.push_back({frame.stamp_ns, frame.T_map_sensor});
    run.wheel.push_back({frame.stamp_ns, frame.T_odom_sensor});
    points += static_cast<double>(frame.scan.size());
    run.scans.push_back(std::move(frame.scan));
  }
  run.mean_points = run.scans.empty() ? 0.0 : points / static_cast<double>(run.scans.size());
  std::fprintf(stderr, "simulated %s: %zu scans, %.0f m, %.0f deg turned, %.0f points/scan, %.1f s\n",
               world_name.c_str(), run.scans.size(), run.path_m, run.turned_deg, run.mean_points, ms_since(t0) / 1000.0);
  return run;
}

struct OdometryRun {
  Timing timing;
  Trajectory poses;
  std::size_t not_registered = 0;
  double iterations = 0.0;  // semmap: mean Newton iterations per registered scan (all levels)
};

// One odometry method as a stateful stepper, so that the methods can take turns scan by scan: a
// change of the machine's load (it is shared) then hits every method alike.
class Method {
 public:
  virtual ~Method() = default;
  virtual Eigen::Isometry3d step(std::size_t i) = 0;  // the pose of scan i; the call is timed
  virtual void untimed_prepare(std::size_t /*i*/) {}   // input conversion, not timed
  OdometryRun result;
};

class SemmapMethod : public Method {
 public:
  SemmapMethod(const SimulatedRun& run, const odometry::LidarOdometryOptions& options, bool wheel_prior)
      : run_(run), odo_(options), wheel_prior_(wheel_prior) {}
  Eigen::Isometry3d step(std::size_t i) override {
    const odometry::OdometryStep s = odo_.process(
        run_.scans[i], wheel_prior_ ? std::optional<Eigen::Isometry3d>(run_.wheel[i].T_frame_body) : std::nullopt);
    if (i > 0) {
      result.not_registered += !s.registered;
      result.iterations += s.iterations / static_cast<double>(run_.scans.size() - 1);
    }
    return s.T_odom_sensor;
  }

 private:
  const SimulatedRun& run_;
  odometry::LidarOdometry odo_;
  bool wheel_prior_;
};

#if defined(SEMMAP_WITH_KISS_ICP)
kiss_icp::pipeline::KISSConfig kiss_icp_config() {
  kiss_icp::pipeline::KISSConfig config;  // the pipeline's defaults, then the documented ones
  config.max_range = 100.0;
  config.min_range = 0.0;
  config.voxel_size = config.max_range / 100.0;
  config.deskew = false;
  config.max_num_threads = 1;
  return config;
}

class KissIcpMethod : public Method {
 public:
  explicit KissIcpMethod(const SimulatedRun& run) : run_(run), kiss_(kiss_icp_config()) {}
  void untimed_prepare(std::size_t i) override {
    frame_.clear();
    for (const Eigen::Vector3f& p : run_.scans[i].points) frame_.push_back(p.cast<double>());
  }
  Eigen::Isometry3d step(std::size_t /*i*/) override {
    kiss_.RegisterFrame(frame_, no_stamps_);
    return Eigen::Isometry3d(kiss_.pose().matrix());
  }

 private:
  const SimulatedRun& run_;
  kiss_icp::pipeline::KissICP kiss_;
  std::vector<Eigen::Vector3d> frame_;
  const std::vector<double> no_stamps_;
};
#endif

void run_interleaved(const SimulatedRun& run, const std::vector<Method*>& methods) {
  for (Method* m : methods) m->result.timing.ms.reserve(run.scans.size());
  for (std::size_t i = 0; i < run.scans.size(); ++i) {
    for (Method* m : methods) {
      m->untimed_prepare(i);
      const auto t0 = Clock::now();
      const Eigen::Isometry3d T = m->step(i);
      m->result.timing.ms.push_back(ms_since(t0));
      m->result.poses.push_back({run.scans[i].stamp_ns, T});
    }
  }
}

// Exploration of semmap's options from the command line (not the defaults: those are in
// LidarOdometryOptions).
bool apply_setting(odometry::LidarOdometryOptions& o, const std::string& kv) {
  const auto eq = kv.find('=');
  if (eq == std::string::npos) return false;
  const std::string key = kv.substr(0, eq), value = kv.substr(eq + 1);
  const double v = std::atof(value.c_str());
  if (key == "voxel_m") o.voxel_m = v;
  else if (key == "max_range_m") o.max_range_m = v;
  else if (key == "min_range_m") o.min_range_m = v;
  else if (key == "keyframe_translation_m") o.keyframe_translation_m = v;
  else if (key == "keyframe_rotation_deg") o.keyframe_rotation_rad = v * M_PI / 180.0;
  else if (key == "local_map_keyframes") o.local_map_keyframes = static_cast<int>(v);
  else if (key == "prior_sigma_translation_m") o.prior_sigma_translation_m = v;
  else if (key == "prior_sigma_rotation_deg") o.prior_sigma_rotation_rad = v * M_PI / 180.0;
  else if (key == "use_prior") o.use_prior = v != 0.0;
  else if (key == "min_eigenvalue_ratio") o.registration.min_eigenvalue_ratio = v;
  else if (key == "min_sigma_fraction") o.registration.min_sigma_fraction = v;
  else if (key == "min_points_per_cell") o.registration.min_points_per_cell = static_cast<int>(v);
  else if (key == "neighbours") o.registration.neighbours = static_cast<int>(v);
  else if (key == "max_iterations") o.registration.max_iterations = static_cast<int>(v);
  else if (key == "coarse_tolerance_factor") o.coarse_tolerance_factor_3d = v;  // the bench's lidar is 3D
  else if (key == "outlier_ratio") o.registration.outlier_ratio = v;
  else if (key == "coarse_level_without_wheel_m") o.coarse_level_without_wheel_m = v;
  else if (key == "floor_cells_height_only") o.floor_cells_height_only = v != 0;
  else if (key == "resolutions_m") {  // comma-separated, coarse to fine; the 3D levels (resolutions_3d_m)
    o.resolutions_3d_m.clear();
    std::stringstream ss(value);
    for (std::string item; std::getline(ss, item, ',');) o.resolutions_3d_m.push_back(std::atof(item.c_str()));
  } else {
    return false;
  }
  return true;
}

struct Row {
  std::string world, method;
  double rate = 0, mean_ms = 0, p95_ms = 0, ate = 0, ate_max = 0, rpe1 = 0, rpe1_deg = 0, rpe10 = 0, rpe10_deg = 0;
  std::size_t not_registered = 0;
  double iterations = 0.0;
};

Row score(const std::string& world, const std::string& method, const OdometryRun& r, const SimulatedRun& run) {
  Row row{world, method};
  row.rate = r.timing.rate();
  row.mean_ms = r.timing.mean();
  row.p95_ms = r.timing.percentile(0.95);
  const auto ate = mapping::absolute_trajectory_error(r.poses, run.truth);
  const auto rpe1 = mapping::relative_pose_error(r.poses, run.truth, 1.0);
  const auto rpe10 = mapping::relative_pose_error(r.poses, run.truth, 10.0);
  row.ate = ate.translation_m.rmse;
  row.ate_max = ate.translation_m.max;
  row.rpe1 = rpe1.translation_m.mean;
  row.rpe1_deg = rpe1.rotation_deg.mean;
  row.rpe10 = rpe10.translation_m.mean;
  row.rpe10_deg = rpe10.rotation_deg.mean;
  row.not_registered = r.not_registered;
  row.iterations = r.iterations;
  return row;
}

void print_row(const Row& r, bool timed) {
  if (timed) {
    const std::string iterations = r.iterations > 0 ? std::to_string(std::lround(r.iterations)) : "-";
    std::printf("| %s | %s | %.1f | %.2f | %.2f | %.3f | %.3f | %.3f / %.2f | %.3f / %.2f | %zu | %s |\n",
                r.world.c_str(), r.method.c_str(), r.rate, r.mean_ms, r.p95_ms, r.ate, r.ate_max, r.rpe1, r.rpe1_deg,
                r.rpe10, r.rpe10_deg, r.not_registered, iterations.c_str());
  } else {
    std::printf("| %s | %s | - | - | - | %.3f | %.3f | %.3f / %.2f | %.3f / %.2f | - | - |\n", r.world.c_str(),
                r.method.c_str(), r.ate, r.ate_max, r.rpe1, r.rpe1_deg, r.rpe10, r.rpe10_deg);
  }
  std::fflush(stdout);
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string item; std::getline(ss, item, ',');) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  double duration_s = 120.0;
  std::vector<std::string> worlds = {"coop_like", "orkla_like", "two_halls", "eval/eval_cross_aisles",
                                     "eval/eval_l_hall"};
  bool peer = true, cv = true;
  std::string out_dir;
  const odometry::LidarOdometryOptions defaults;
  odometry::LidarOdometryOptions options;  // the variant's: the defaults with --set applied
  std::vector<std::string> settings;
  for (int i = 1; i < argc; ++i) {
    const std::string_view a = argv[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", argv[i]);
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--duration") {
      duration_s = std::atof(value().c_str());
    } else if (a == "--worlds") {
      worlds = split(value());
    } else if (a == "--no-peer") {
      peer = false;
    } else if (a == "--out") {
      out_dir = value();
      std::filesystem::create_directories(out_dir);
    } else if (a == "--no-cv") {
      cv = false;
    } else if (a == "--set") {
      const std::string kv = value();
      if (!apply_setting(options, kv)) {
        std::fprintf(stderr, "--set %s: unknown key or no '='\n", kv.c_str());
        return 2;
      }
      settings.push_back(kv);
    } else {
      std::fprintf(stderr,
                   "usage: odometry_bench [--duration S (0: whole route)] [--worlds a,b] [--no-peer] [--no-cv] [--out DIR] "
                   "[--set key=value]...\n");
      return 2;
    }
  }
  if (auto e = options.Validate()) {
    std::fprintf(stderr, "options: %s: %s\n", e->field.c_str(), e->rule.c_str());
    return 2;
  }
#if !defined(SEMMAP_WITH_KISS_ICP)
  if (peer) {
    std::printf("KISS-ICP peer skipped: this build has none. Enable it with bench/peers/kiss_icp.sh (configure with "
                "-DSEMMAP_KISS_ICP_SOURCE=DIR -DSEMMAP_SOPHUS_INCLUDE_DIR=DIR).\n\n");
    peer = false;
  }
#endif
  const std::optional<int> cpu = semmap::bench::pin_to_current_cpu();
  if (cpu) {
    std::printf("Pinned to CPU %d (sched_setaffinity); every method runs on one thread.\n", *cpu);
  } else {
    std::printf("(not pinned: sched_setaffinity failed; single-threaded)\n");
  }
  std::printf("Routes: %s; lidar 16 x 1800 beams (VLP-16-like), people on.", duration_s > 0
                                                                               ? ("first " + std::to_string(static_cast<int>(duration_s)) + " s of each").c_str()
                                                                               : "whole");
  for (const auto& s : settings) std::printf(" semmap variant: --set %s.", s.c_str());
  std::printf("\n\n| world | method | scans/s | mean ms | p95 ms | ATE rmse m | ATE max m | RPE 1 m m / deg | RPE 10 m m / deg | not registered | iterations/scan |\n");
  std::printf("|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
  std::vector<Row> rows;
  const auto t_all = Clock::now();
  for (const std::string& world : worlds) {
    const SimulatedRun run = simulate(world, duration_s);
    const std::string label = world_label(world) + " (" + std::to_string(run.scans.size()) + " scans, " +
                              std::to_string(static_cast<int>(std::lround(run.path_m))) + " m)";
    std::string file_stem = world_label(world);
    std::replace(file_stem.begin(), file_stem.end(), '/', '_');
    const auto keep = [&](const std::string& method, const std::string& file, const OdometryRun& r) {
      rows.push_back(score(label, method, r, run));
      print_row(rows.back(), true);
      if (!out_dir.empty()) write_tum(out_dir + "/" + file_stem + "_" + file + ".tum", r.poses);
    };
    if (!out_dir.empty()) write_tum(out_dir + "/" + file_stem + "_truth.tum", run.truth);
    std::vector<std::pair<std::string, std::string>> names;  // table name, file name
    std::vector<std::unique_ptr<Method>> methods;
    names.emplace_back("semmap, wheel prior", "semmap_wheel");
    methods.push_back(std::make_unique<SemmapMethod>(run, defaults, true));
    if (cv) {
      names.emplace_back("semmap, constant velocity", "semmap_cv");
      methods.push_back(std::make_unique<SemmapMethod>(run, defaults, false));
    }
    if (!settings.empty()) {
      names.emplace_back("semmap variant, wheel prior", "variant_wheel");
      methods.push_back(std::make_unique<SemmapMethod>(run, options, true));
      if (cv) {
        names.emplace_back("semmap variant, constant velocity", "variant_cv");
        methods.push_back(std::make_unique<SemmapMethod>(run, options, false));
      }
    }
#if defined(SEMMAP_WITH_KISS_ICP)
    if (peer) {
      names.emplace_back("KISS-ICP (defaults, 1 thread)", "kiss_icp");
      methods.push_back(std::make_unique<KissIcpMethod>(run));
    }
#endif
    std::vector<Method*> raw;
    for (auto& m : methods) raw.push_back(m.get());
    std::fprintf(stderr, "  %zu methods, interleaved scan by scan\n", raw.size());
    run_interleaved(run, raw);
    for (std::size_t k = 0; k < methods.size(); ++k) keep(names[k].first, names[k].second, methods[k]->result);
    OdometryRun wheel;
    wheel.poses = run.wheel;
    print_row(score(label, "wheel odometry (simulated)", wheel, run), false);
  }
  // Ratios within this run: semmap against KISS-ICP, world by world.
  if (peer) {
    std::printf("\n| world | semmap row | ATE semmap / KISS-ICP | scans/s semmap / KISS-ICP |\n|---|---|---:|---:|\n");
    for (const Row& k : rows) {
      if (k.method.rfind("KISS-ICP", 0) != 0) continue;
      for (const Row& r : rows) {
        if (r.world != k.world || r.method.rfind("semmap", 0) != 0) continue;
        std::printf("| %s | %s | %.2f | %.2f |\n", r.world.c_str(), r.method.c_str(), r.ate / k.ate, r.rate / k.rate);
      }
    }
  }
  std::fprintf(stderr, "total %.1f s\n", ms_since(t_all) / 1000.0);
  return 0;
}
