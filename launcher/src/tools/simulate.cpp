// semmap simulate: run the warehouse simulator offline and write its output (docs/formats.md).
#include <iostream>

#include "semmap/sim/outputs.hpp"
#include "semmap/sim/world.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct SimulateArgs {
  std::string world;
  std::string out_dir;
  semmap::sim::SimulationOptions options;
  bool ground_truth_only = false;
};

int simulate(const SimulateArgs& args) {
  if (auto error = args.options.Validate()) {
    std::cerr << "semmap simulate: " << error->field << ": " << error->rule << "\n";
    return 2;
  }
  check_outputs({{"--world", args.world}}, {{"--out", args.out_dir, true}});
  const semmap::sim::BuiltWorld world = semmap::sim::build_world(semmap::sim::read_world(args.world));
  std::size_t production = 0;
  for (const auto& slot : world.pick_slots) production += slot.in_production;
  std::cerr << "semmap simulate: world " << world.world.name << ": " << world.racks.size() << " racks, "
            << world.pick_slots.size() << " pick-slots (" << production << " in production), " << world.boxes.size()
            << " boxes\n";
  semmap::OutputStage stage(args.out_dir);  // every file appears at the end, or none
  semmap::sim::write_ground_truth(world, stage.path("ground_truth"));
  if (args.ground_truth_only) {
    stage.commit();
    std::cout << "wrote the ground truth to " << args.out_dir << "/ground_truth\n";
    return 0;
  }
  semmap::sim::Simulation simulation(world, args.options);
  std::cerr << "semmap simulate: " << simulation.step_count() << " steps x " << args.options.robots << " robot(s) at "
            << args.options.lidar.rate_hz << " Hz\n";
  std::size_t last_percent = 0;
  const auto summary = semmap::sim::write_simulation_run(simulation, stage.staging_dir(), [&](std::size_t i, std::size_t n) {
    const std::size_t percent = 100 * i / n;
    if (percent >= last_percent + 10 || i == n) {
      last_percent = percent;
      std::cerr << "semmap simulate: " << percent << "% (" << i << " of " << n << " steps)\n";
    }
  });
  stage.commit();
  std::cout << "wrote " << summary.scans << " scans (" << summary.points << " points), " << summary.detections
            << " people detections and the ground truth to " << args.out_dir << "\n";
  return 0;
}

}  // namespace

Tool add_simulate(CLI::App& app) {
  auto* command = app.add_subcommand("simulate", "run the warehouse simulator: scans, poses, odometry, people, ground truth");
  auto args = std::make_shared<SimulateArgs>();
  auto no_people = std::make_shared<bool>(false);
  command->add_option("--world", args->world, "world file, e.g. config/worlds/coop_like.yaml")->required();
  command->add_option("--out", args->out_dir, "output directory")->required();
  command->add_option("--seed", args->options.seed, "random seed (0: the world's)")->capture_default_str();
  command->add_option("--robots", args->options.robots, "robots on the route")->capture_default_str();
  command->add_option("--duration", args->options.duration_s, "seconds to simulate (0: the whole route)")->capture_default_str();
  command->add_option("--speed", args->options.speed_mps, "robot speed, m/s")->capture_default_str();
  command->add_option("--rate", args->options.lidar.rate_hz, "lidar scans per second")->capture_default_str();
  command->add_option("--azimuth-step", args->options.lidar.azimuth_step_deg, "lidar azimuth step, degrees")
      ->capture_default_str();
  command->add_flag("--no-people", *no_people, "no walkers");
  command->add_flag("--ground-truth-only", args->ground_truth_only, "write ground_truth/ only (no run)");
  return {command, [=] {
            args->options.people = !*no_people;
            return simulate(*args);
          }};
}

}  // namespace semmap::tools
