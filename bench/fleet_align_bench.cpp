// Inter-robot alignment (components/fleet_align) on two simulated robots that do not share a frame,
// printed as markdown.
//
// Two robots drive the world's route, robot 1 forwards and robot 2 backwards (people walking, VLP-16
// scans at --azimuth deg). Each is mapped by the OfflineMapper (lidar odometry with its own wheel
// odometry as the prior, keyframe graph with loop closure) from its own start: the lidar odometry's
// frame is the robot's first pose (its wheel odometry is re-based to the identity there too), so
// neither map knows the other's frame; robot 2's is also turned by --yaw2. Then FleetAligner aligns
// robot 2 to robot 1 with both pose graphs.
//
// Printed: the recovered T_1_2 against the truth (translation m, yaw deg), before (the cluster mean)
// and after the joint optimisation; the report's counts; the ATE of both robots' keyframes in robot
// 1's frame against the truth in that frame (no fitting: an alignment error shows in full), beside
// each robot's own map placed by the true frame (what a perfect alignment of the unchanged maps
// would give); the time of matching and of the joint optimisation.
//
// Options: --yaw2 DEG (robot 2's map frame turned by this about its start, default 30), --world NAME (config/worlds, default coop_like), --duration S (per robot; 0 = the whole
// route, the default), --azimuth DEG (default 0.4), --control WORLD (also align robot 1 to robot 2
// of another world: must not align), --min-overlap F (the option, default its default), --cache DIR (keep the mapped robots there and reuse them).

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/fleet_align/fleet_aligner.hpp"
#include "semmap/mapping/offline_mapper.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/simulation.hpp"
#include "semmap/sim/world.hpp"

namespace {

using namespace semmap;
using Clock = std::chrono::steady_clock;
constexpr double kDeg = M_PI / 180.0;

double s_since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

struct MappedRobot {
  mapping::MappingResult result;
  Trajectory truth;  // T_world_sensor per scan
  double path_m = 0.0;
  double seconds = 0.0;
};

// Simulates the robots of one world and maps each from its own start, scan by scan (the scans are
// not kept: two whole routes would not fit in memory).
std::vector<MappedRobot> simulate_and_map(const std::string& world_name, int robots, int first_robot, double duration_s,
                                          double azimuth_deg) {
  const sim::BuiltWorld world =
      sim::build_world(sim::read_world(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/" + world_name + ".yaml"));
  sim::SimulationOptions options;
  options.duration_s = duration_s;
  options.lidar.azimuth_step_deg = azimuth_deg;
  options.robots = robots;
  options.first_robot = first_robot;
  sim::Simulation simulation(world, options);
  std::vector<mapping::OfflineMapper> mappers;
  for (int k = 0; k < robots; ++k) mappers.emplace_back(mapping::MappingOptions{});
  std::vector<MappedRobot> out(static_cast<std::size_t>(robots));
  std::vector<Eigen::Isometry3d> T_start_odom(static_cast<std::size_t>(robots));
  const auto t0 = Clock::now();
  for (std::size_t i = 0; i < simulation.step_count(); ++i) {
    std::vector<sim::RobotFrame> frames = simulation.step(i);
    for (std::size_t k = 0; k < frames.size(); ++k) {
      sim::RobotFrame& f = frames[k];
      if (i == 0) T_start_odom[k] = f.T_odom_sensor.inverse();
      MappedRobot& robot = out[k];
      if (!robot.truth.empty()) robot.path_m += (f.T_map_sensor.translation() - robot.truth.back().T_frame_body.translation()).norm();
      robot.truth.push_back({f.stamp_ns, f.T_map_sensor});
      f.scan.stamp_ns = f.stamp_ns;
      const auto tm = Clock::now();
      mappers[k].add({std::move(f.scan), T_start_odom[k] * f.T_odom_sensor});
      robot.seconds += s_since(tm);
    }
    if ((i + 1) % 1000 == 0) std::fprintf(stderr, "  %s: %zu / %zu steps\n", world_name.c_str(), i + 1, simulation.step_count());
  }
  for (int k = 0; k < robots; ++k) {
    const auto tm = Clock::now();
    out[static_cast<std::size_t>(k)].result = mappers[static_cast<std::size_t>(k)].finish();
    out[static_cast<std::size_t>(k)].seconds += s_since(tm);
  }
  std::fprintf(stderr, "simulated and mapped %s: %zu steps, %.1f s\n", world_name.c_str(), simulation.step_count(), s_since(t0));
  return out;
}

// --cache DIR: the mapped robots are written once and read back on later runs with the same
// arguments, so the alignment can be re-run without simulating and mapping again.
void save_robot(const std::filesystem::path& dir, const MappedRobot& r) {
  std::filesystem::create_directories(dir);
  write_tum((dir / "keyframes.tum").string(), r.result.keyframe_poses);
  write_tum((dir / "truth.tum").string(), r.truth);
  write_g2o((dir / "graph.g2o").string(), r.result.graph);
  for (std::size_t k = 0; k < r.result.keyframe_clouds.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "kf_%05zu.pcd", k);
    write_pcd((dir / name).string(), r.result.keyframe_clouds[k]);
  }
  std::ofstream((dir / "meta.txt").string()) << r.path_m << " " << r.seconds << " " << r.result.loop_closures << "\n";
}

MappedRobot load_robot(const std::filesystem::path& dir) {
  MappedRobot r;
  r.result.keyframe_poses = read_tum((dir / "keyframes.tum").string());
  r.truth = read_tum((dir / "truth.tum").string());
  r.result.graph = read_g2o((dir / "graph.g2o").string());
  for (std::size_t k = 0; k < r.result.keyframe_poses.size(); ++k) {
    char name[32];
    std::snprintf(name, sizeof(name), "kf_%05zu.pcd", k);
    r.result.keyframe_clouds.push_back(read_pcd((dir / name).string()));
  }
  std::ifstream((dir / "meta.txt").string()) >> r.path_m >> r.seconds >> r.result.loop_closures;
  return r;
}

std::vector<MappedRobot> cached_robots(const std::string& cache, const std::string& key, const std::string& world_name,
                                       int robots, int first_robot, double duration_s, double azimuth_deg) {
  const std::filesystem::path dir = std::filesystem::path(cache) / key;
  std::vector<MappedRobot> out;
  if (!cache.empty() && std::filesystem::exists(dir / "done")) {
    for (int k = 0; k < robots; ++k) out.push_back(load_robot(dir / ("robot" + std::to_string(k))));
    std::fprintf(stderr, "read %s from %s\n", key.c_str(), dir.c_str());
    return out;
  }
  out = simulate_and_map(world_name, robots, first_robot, duration_s, azimuth_deg);
  if (!cache.empty()) {
    for (int k = 0; k < robots; ++k) save_robot(dir / ("robot" + std::to_string(k)), out[static_cast<std::size_t>(k)]);
    std::ofstream((dir / "done").string()) << "ok\n";
  }
  return out;
}

void add_robot(fleet_align::FleetAligner& aligner, const std::string& id, const mapping::MappingResult& r) {
  for (std::size_t k = 0; k < r.keyframe_poses.size(); ++k) {
    fleet_align::AlignmentKeyframe kf;
    kf.id = k;
    kf.stamp_ns = r.keyframe_poses[k].stamp_ns;
    kf.T_map_sensor = r.keyframe_poses[k].T_frame_body;
    kf.cloud = r.keyframe_clouds[k];
    aligner.add_keyframe(id, std::move(kf));
  }
  aligner.set_pose_graph(id, r.graph);
}

const Eigen::Isometry3d* truth_at(const Trajectory& truth, std::int64_t stamp_ns) {
  for (const auto& p : truth) {
    if (p.stamp_ns == stamp_ns) return &p.T_frame_body;
  }
  return nullptr;
}

// RMS and max of |T_1_world * truth - estimate| over the keyframes (positions, no fitting).
struct Ate {
  double rms_m = 0.0, max_m = 0.0;
};
Ate ate_in_frame(const std::vector<Eigen::Isometry3d>& T_1_keyframes, const Trajectory& keyframes,
                 const Trajectory& truth, const Eigen::Isometry3d& T_1_world) {
  Ate a;
  double sum = 0.0;
  std::size_t n = 0;
  for (std::size_t k = 0; k < keyframes.size(); ++k) {
    const Eigen::Isometry3d* T = truth_at(truth, keyframes[k].stamp_ns);
    if (!T) continue;
    const double e = ((T_1_world * *T).translation() - T_1_keyframes[k].translation()).norm();
    sum += e * e;
    a.max_m = std::max(a.max_m, e);
    ++n;
  }
  a.rms_m = n ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
  return a;
}

std::vector<Eigen::Isometry3d> placed(const Trajectory& keyframes, const Eigen::Isometry3d& T_1_own) {
  std::vector<Eigen::Isometry3d> out;
  for (const auto& p : keyframes) out.push_back(T_1_own * p.T_frame_body);
  return out;
}

// Accepted pairs split by whether their frame hypothesis is the true frame (within the cluster
// tolerances): do overlap or score tell a right match from a slid one?
void print_pair_classes(const fleet_align::AlignmentReport& r, const mapping::MappingResult& a,
                        const mapping::MappingResult& b, const Eigen::Isometry3d& T_a_b_true,
                        const fleet_align::ClusterOptions& tolerance) {
  struct Stats {
    std::size_t n = 0;
    double overlap_min = 1.0, overlap_sum = 0.0, overlap_max = 0.0, score_sum = 0.0;
  } right, slid;
  for (const auto& p : r.pairs) {
    if (!p.accepted) continue;
    const Eigen::Isometry3d T = a.keyframe_poses[p.keyframe_a].T_frame_body * p.T_a_b *
                                b.keyframe_poses[p.keyframe_b].T_frame_body.inverse();
    const Eigen::Isometry3d e = T_a_b_true.inverse() * T;
    const bool ok = e.translation().norm() <= tolerance.translation_tolerance_m &&
                    std::abs(fleet_align::yaw_of(e)) <= tolerance.yaw_tolerance_rad;
    Stats& s = ok ? right : slid;
    ++s.n;
    s.overlap_min = std::min(s.overlap_min, p.overlap);
    s.overlap_max = std::max(s.overlap_max, p.overlap);
    s.overlap_sum += p.overlap;
    s.score_sum += p.score;
  }
  std::printf("\n| accepted pairs | count | overlap min / mean / max | mean D2D score |\n|---|---|---|---|\n");
  for (const auto& [name, s] : {std::pair<const char*, Stats>{"true frame", right}, {"another frame", slid}}) {
    if (s.n == 0) continue;
    std::printf("| %s | %zu | %.2f / %.2f / %.2f | %.0f |\n", name, s.n, s.overlap_min,
                s.overlap_sum / static_cast<double>(s.n), s.overlap_max, s.score_sum / static_cast<double>(s.n));
  }
}

void print_report(const fleet_align::AlignmentReport& r, const std::optional<Eigen::Isometry3d>& T_a_b_true) {
  std::printf("- status: **%s**; %s\n", fleet_align::to_string(r.status), r.reason.c_str());
  std::printf("- keyframes %zu and %zu; match %.1f s, joint optimisation %.2f s (%s)\n", r.keyframes_a, r.keyframes_b,
              r.match_ms / 1000.0, r.optimize_ms / 1000.0, r.optimizer_message.c_str());
  if (!T_a_b_true) return;
  std::printf("\n| strongest frame clusters | matches | distinct places | off the truth |\n|---|---|---|---|\n");
  for (const auto& c : r.strongest_clusters) {
    const Eigen::Isometry3d e = T_a_b_true->inverse() * c.T_a_b;
    std::printf("| (%.2f, %.2f) m, %.2f deg | %zu | %zu | %.2f m, %.2f deg |\n", c.T_a_b.translation().x(),
                c.T_a_b.translation().y(), fleet_align::yaw_of(c.T_a_b) / kDeg, c.matches, c.places,
                e.translation().norm(), std::abs(fleet_align::yaw_of(e)) / kDeg);
  }
}

}  // namespace

int main(int argc, char** argv) {
  std::string world = "coop_like";
  std::string control, cache;
  double duration_s = 0.0, azimuth_deg = 0.4, yaw2_deg = 30.0, min_overlap = -1.0;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    const bool has_value = i + 1 < argc;
    if (arg == "--world" && has_value) world = argv[++i];
    else if (arg == "--control" && has_value) control = argv[++i];
    else if (arg == "--cache" && has_value) cache = argv[++i];
    else if (arg == "--yaw2" && has_value) yaw2_deg = std::atof(argv[++i]);
    else if (arg == "--min-overlap" && has_value) min_overlap = std::atof(argv[++i]);
    else if (arg == "--duration" && has_value) duration_s = std::atof(argv[++i]);
    else if (arg == "--azimuth" && has_value) azimuth_deg = std::atof(argv[++i]);
    else {
      std::fprintf(stderr, "usage: fleet_align_bench [--world NAME] [--duration S] [--azimuth DEG] [--control WORLD] [--cache DIR] [--yaw2 DEG] [--min-overlap F]\n");
      return 2;
    }
  }
  char key[160];
  std::snprintf(key, sizeof(key), "%s_%g_%g", world.c_str(), duration_s, azimuth_deg);
  const std::vector<MappedRobot> robots = cached_robots(cache, key, world, 2, 0, duration_s, azimuth_deg);
  const MappedRobot& r1 = robots[0];
  MappedRobot r2 = robots[1];
  // The lidar odometry's frame is its robot's first pose, and on coop_like both robots start heading
  // east, so the unknown would be a pure shift. Robot 2's map (keyframe poses and graph) is therefore
  // re-expressed in a frame turned by --yaw2 about its origin: a rigid change of frame of the same
  // map, which is exactly the unknown the aligner has to find.
  const Eigen::Isometry3d T_2_start = Eigen::Isometry3d(Eigen::AngleAxisd(yaw2_deg * kDeg, Eigen::Vector3d::UnitZ()));
  for (auto& p : r2.result.keyframe_poses) p.T_frame_body = T_2_start * p.T_frame_body;
  for (auto& v : r2.result.graph.vertices) v.T_world_vertex = T_2_start * v.T_world_vertex;
  // Each map frame is its robot's first pose (robot 2's turned); robot 1's is the fleet frame.
  const Eigen::Isometry3d T_world_1 = r1.truth.front().T_frame_body;
  const Eigen::Isometry3d T_world_2 = r2.truth.front().T_frame_body * T_2_start.inverse();
  const Eigen::Isometry3d T_1_2_true = T_world_1.inverse() * T_world_2;

  fleet_align::FleetAlignOptions options;
  if (min_overlap >= 0.0) options.min_overlap = min_overlap;
  fleet_align::FleetAligner aligner(options);
  add_robot(aligner, "robot1", r1.result);
  add_robot(aligner, "robot2", r2.result);
  const auto t0 = Clock::now();
  const fleet_align::AlignmentOutcome outcome = aligner.align("robot1", "robot2");
  const double align_s = s_since(t0);

  std::printf("### %s, two robots (forwards / backwards), %s, azimuth step %.2f deg, robot 2's frame turned %.0f deg\n\n",
              world.c_str(), duration_s > 0 ? (std::to_string(static_cast<int>(duration_s)) + " s each").c_str() : "whole route",
              azimuth_deg, yaw2_deg);
  std::printf("| robot | path | keyframes | own loop closures | mapping time |\n|---|---|---|---|---|\n");
  for (int k = 0; k < 2; ++k) {
    const MappedRobot& r = robots[static_cast<std::size_t>(k)];
    std::printf("| robot%d | %.0f m | %zu | %zu | %.1f s |\n", k + 1, r.path_m, r.result.keyframe_poses.size(),
                r.result.loop_closures, r.seconds);
  }
  std::printf("\nTrue T_1_2: (%.2f, %.2f, %.2f) m, yaw %.2f deg\n\n", T_1_2_true.translation().x(),
              T_1_2_true.translation().y(), T_1_2_true.translation().z(), fleet_align::yaw_of(T_1_2_true) / kDeg);
  print_report(outcome.report, T_1_2_true);
  print_pair_classes(outcome.report, r1.result, r2.result, T_1_2_true, options.cluster);
  std::printf("\n- alignment call, wall clock: %.1f s\n\n", align_s);
  if (outcome.alignment) {
    const auto& a = *outcome.alignment;
    const Eigen::Isometry3d e_cluster = T_1_2_true.inverse() * a.T_fleet_robot_cluster;
    const Eigen::Isometry3d e_joint = T_1_2_true.inverse() * a.T_fleet_robot;
    std::printf("| T_1_2 | translation error | yaw error |\n|---|---|---|\n");
    std::printf("| cluster mean (before the joint optimisation) | %.3f m | %.3f deg |\n", e_cluster.translation().norm(),
                std::abs(fleet_align::yaw_of(e_cluster)) / kDeg);
    std::printf("| joint optimisation (%zu inter-robot edges) | %.3f m | %.3f deg |\n\n", a.inter_robot_edges,
                e_joint.translation().norm(), std::abs(fleet_align::yaw_of(e_joint)) / kDeg);
    const Eigen::Isometry3d T_1_world = T_world_1.inverse();
    const Ate own1 = ate_in_frame(placed(r1.result.keyframe_poses, Eigen::Isometry3d::Identity()), r1.result.keyframe_poses, r1.truth, T_1_world);
    const Ate own2 = ate_in_frame(placed(r2.result.keyframe_poses, T_1_2_true), r2.result.keyframe_poses, r2.truth, T_1_world);
    const Ate j1 = ate_in_frame(a.T_fleet_keyframes_reference, r1.result.keyframe_poses, r1.truth, T_1_world);
    const Ate j2 = ate_in_frame(a.T_fleet_keyframes_robot, r2.result.keyframe_poses, r2.truth, T_1_world);
    std::printf("| keyframes in robot 1's frame vs truth (no fit) | robot1 RMS / max | robot2 RMS / max |\n|---|---|---|\n");
    std::printf("| own maps, robot 2 placed by the true T_1_2 | %.3f / %.3f m | %.3f / %.3f m |\n", own1.rms_m, own1.max_m,
                own2.rms_m, own2.max_m);
    std::printf("| joint map | %.3f / %.3f m | %.3f / %.3f m |\n\n", j1.rms_m, j1.max_m, j2.rms_m, j2.max_m);
  }
  if (!control.empty()) {
    // Robot 2 of another world against robot 1 of this one: there is no frame to find.
    std::snprintf(key, sizeof(key), "%s_robot2_%g_%g", control.c_str(), duration_s, azimuth_deg);
    const std::vector<MappedRobot> other = cached_robots(cache, key, control, 1, 1, duration_s, azimuth_deg);
    add_robot(aligner, "other", other[0].result);
    const auto tc = Clock::now();
    const fleet_align::AlignmentOutcome none = aligner.align("robot1", "other");
    std::printf("Control: robot 2 of %s (%zu keyframes) against robot 1 of %s, %.1f s:\n\n", control.c_str(),
                other[0].result.keyframe_poses.size(), world.c_str(), s_since(tc));
    print_report(none.report, std::nullopt);
    std::printf("\n");
  }
  return 0;
}
