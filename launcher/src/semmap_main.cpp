// semmap: the offline tools, one subcommand per capability, for users with recorded data and no DDS.
#include <CLI/CLI.hpp>

#include <filesystem>
#include <iostream>

#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/core/synthetic_scans.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/sim/outputs.hpp"
#include "semmap/sim/world.hpp"

namespace {

int synth_scans(const std::string& out_dir, const semmap::SyntheticScanOptions& options) {
  if (auto error = options.Validate()) {
    std::cerr << "semmap synth-scans: --" << error->field << ": " << error->rule << "\n";
    return 2;
  }
  std::filesystem::create_directories(out_dir);
  const semmap::SyntheticSequence sequence = semmap::make_synthetic_sequence(options);
  for (std::size_t i = 0; i < sequence.scans.size(); ++i) {
    char name[32];
    std::snprintf(name, sizeof(name), "/%06zu.pcd", i);
    semmap::write_pcd(out_dir + name, sequence.scans[i]);
  }
  semmap::write_tum(out_dir + "/ground_truth.tum", sequence.T_map_sensor);
  std::cout << "wrote " << sequence.scans.size() << " scans (" << sequence.scans.front().size()
            << " points in the first) and ground_truth.tum to " << out_dir << "\n";
  return 0;
}

int info(const std::string& path) {
  const std::string ext = std::filesystem::path(path).extension().string();
  if (ext == ".pcd" || ext == ".bin" || ext == ".ply") {
    const semmap::PointCloud cloud = ext == ".pcd"   ? semmap::read_pcd(path)
                                     : ext == ".ply" ? semmap::read_ply(path)
                                                     : semmap::read_kitti_bin(path);
    Eigen::Vector3f lo = Eigen::Vector3f::Constant(INFINITY), hi = Eigen::Vector3f::Constant(-INFINITY);
    std::size_t finite = 0;
    for (const auto& p : cloud.points) {
      if (!p.allFinite()) continue;
      ++finite;
      lo = lo.cwiseMin(p);
      hi = hi.cwiseMax(p);
    }
    std::cout << path << ": " << cloud.size() << " points (" << finite << " finite), intensity "
              << (cloud.has_intensity() ? "yes" : "no") << "\n";
    if (finite > 0) {
      std::cout << "  bounds x [" << lo.x() << ", " << hi.x() << "] y [" << lo.y() << ", " << hi.y() << "] z ["
                << lo.z() << ", " << hi.z() << "] m\n";
    }
    return 0;
  }
  if (ext == ".tum" || ext == ".txt") {
    const semmap::Trajectory t = semmap::read_tum(path);
    double length = 0;
    for (std::size_t i = 1; i < t.size(); ++i) {
      length += (t[i].T_frame_body.translation() - t[i - 1].T_frame_body.translation()).norm();
    }
    std::cout << path << ": " << t.size() << " poses, path length " << length << " m";
    if (t.size() > 1) std::cout << ", " << (t.back().stamp_ns - t.front().stamp_ns) * 1e-9 << " s";
    std::cout << "\n";
    return 0;
  }
  std::cerr << "semmap info: " << path << ": unknown file kind (.pcd, .ply, .bin, .tum or .txt)\n";
  return 2;
}

struct SimulateArgs {
  std::string world;
  std::string out_dir;
  semmap::sim::SimulationOptions options;
};

int simulate(const SimulateArgs& args) {
  if (auto error = args.options.Validate()) {
    std::cerr << "semmap simulate: " << error->field << ": " << error->rule << "\n";
    return 2;
  }
  const semmap::sim::BuiltWorld world = semmap::sim::build_world(semmap::sim::read_world(args.world));
  std::size_t production = 0;
  for (const auto& slot : world.pick_slots) production += slot.in_production;
  std::cerr << "semmap simulate: world " << world.world.name << ": " << world.racks.size() << " racks, "
            << world.pick_slots.size() << " pick-slots (" << production << " in production), " << world.boxes.size()
            << " boxes\n";
  semmap::sim::write_ground_truth(world, args.out_dir + "/ground_truth");
  semmap::sim::Simulation simulation(world, args.options);
  std::cerr << "semmap simulate: " << simulation.step_count() << " steps x " << args.options.robots << " robot(s) at "
            << args.options.lidar.rate_hz << " Hz\n";
  std::size_t last_percent = 0;
  const auto summary = semmap::sim::write_simulation_run(simulation, args.out_dir, [&](std::size_t i, std::size_t n) {
    const std::size_t percent = 100 * i / n;
    if (percent >= last_percent + 10 || i == n) {
      last_percent = percent;
      std::cerr << "semmap simulate: " << percent << "% (" << i << " of " << n << " steps)\n";
    }
  });
  std::cout << "wrote " << summary.scans << " scans (" << summary.points << " points), " << summary.detections
            << " people detections and the ground truth to " << args.out_dir << "\n";
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"semmap: unsupervised semantic mapping for warehouse robot fleets (offline tools)"};
  app.require_subcommand(1);

  auto* synth = app.add_subcommand("synth-scans", "write the synthetic room's scan sequence as PCD files + ground_truth.tum");
  std::string out_dir;
  semmap::SyntheticScanOptions synth_options;
  synth->add_option("--out", out_dir, "output directory")->required();
  synth->add_option("--count", synth_options.scan_count, "number of scans")->capture_default_str();
  synth->add_option("--points-per-ring", synth_options.points_per_ring, "azimuth steps per lidar ring")->capture_default_str();
  synth->add_option("--rings", synth_options.rings, "lidar rings")->capture_default_str();

  auto* info_cmd = app.add_subcommand("info", "summarise a point cloud (.pcd, .ply, KITTI .bin) or a TUM trajectory");
  std::string info_path;
  info_cmd->add_option("file", info_path, "the file")->required();

  auto* sim_cmd = app.add_subcommand("simulate", "run the warehouse simulator: scans, poses, odometry, people, ground truth");
  SimulateArgs sim_args;
  sim_cmd->add_option("--world", sim_args.world, "world file, e.g. config/worlds/coop_like.yaml")->required();
  sim_cmd->add_option("--out", sim_args.out_dir, "output directory")->required();
  sim_cmd->add_option("--seed", sim_args.options.seed, "random seed (0: the world's)")->capture_default_str();
  sim_cmd->add_option("--robots", sim_args.options.robots, "robots on the route")->capture_default_str();
  sim_cmd->add_option("--duration", sim_args.options.duration_s, "seconds to simulate (0: the whole route)")->capture_default_str();
  sim_cmd->add_option("--speed", sim_args.options.speed_mps, "robot speed, m/s")->capture_default_str();
  sim_cmd->add_option("--rate", sim_args.options.lidar.rate_hz, "lidar scans per second")->capture_default_str();
  sim_cmd->add_option("--azimuth-step", sim_args.options.lidar.azimuth_step_deg, "lidar azimuth step, degrees")
      ->capture_default_str();
  bool no_people = false;
  sim_cmd->add_flag("--no-people", no_people, "no walkers");

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : 2;
  }
  try {
    if (*synth) return synth_scans(out_dir, synth_options);
    if (*info_cmd) return info(info_path);
    if (*sim_cmd) {
      sim_args.options.people = !no_people;
      return simulate(sim_args);
    }
  } catch (const semmap::config::ConfigError& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 2;
  } catch (const semmap::ParseError& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 2;
  } catch (const std::exception& e) {
    std::cerr << "semmap: " << e.what() << "\n";
    return 1;
  }
  return 0;
}
