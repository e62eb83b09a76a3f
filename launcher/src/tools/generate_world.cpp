// semmap generate-world: a warehouse drawn at random from a family (docs/simulator.md), as a world
// file semmap simulate reads, and optionally its plan as a PNG.
#include <fstream>
#include <iostream>

#include "semmap/sim/outputs.hpp"
#include "semmap/sim/world_generator.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct GenerateWorldArgs {
  std::uint32_t seed = 0;
  std::string kind = "narrow";
  std::string out_path, png_path;
};

int run_generate_world(const GenerateWorldArgs& args) {
  check_outputs({}, {{"--out", args.out_path}, {"--png", args.png_path}});
  sim::WorldGeneratorOptions options;
  options.seed = args.seed;
  options.kind = *sim::world_kind_from_string(args.kind);  // CLI checked the name
  const sim::World world = sim::generate_world(options);
  write_output_file(args.out_path, [&](const std::string& path) {
    std::ofstream out(path);
    out << sim::world_to_yaml(world);
    if (!out) throw std::runtime_error(path + ": write failed");
  });
  const sim::BuiltWorld built = sim::build_world(world);
  if (!args.png_path.empty()) {
    write_output_file(args.png_path, [&](const std::string& path) { sim::write_world_png(built, path); });
  }
  std::size_t single = 0, turned = 0;
  for (const sim::RackLane& r : world.racks) {
    single += !r.double_sided;
    turned += r.yaw_rad != 0;
  }
  double route_m = 0;
  for (std::size_t i = 0; i + 1 < world.route_m.size(); ++i) route_m += (world.route_m[i + 1] - world.route_m[i]).norm();
  std::printf("%s: %zu halls, %zu racks (%zu single, %zu turned), %zu pick-slots, %zu structures, %d walkers, route %.0f m\n",
              world.name.c_str(), world.halls.size(), world.racks.size(), single, turned, built.pick_slots.size(),
              world.structures.size(), world.people.count, route_m);
  std::printf("wrote %s%s%s\n", args.out_path.c_str(), args.png_path.empty() ? "" : " and ", args.png_path.c_str());
  return 0;
}

}  // namespace

Tool add_generate_world(CLI::App& app) {
  auto* command = app.add_subcommand("generate-world", "draw a warehouse world from a family, for semmap simulate");
  auto args = std::make_shared<GenerateWorldArgs>();
  command->add_option("--seed", args->seed, "which world of the family")->capture_default_str();
  command->add_option("--kind", args->kind, "narrow, mixed, open or two-halls")
      ->check(CLI::IsMember({"narrow", "mixed", "open", "two-halls"}))
      ->capture_default_str();
  command->add_option("--out", args->out_path, "world YAML to write")->required();
  command->add_option("--png", args->png_path, "the world's plan as a PNG");
  return {command, [=] { return run_generate_world(*args); }};
}

}  // namespace semmap::tools
