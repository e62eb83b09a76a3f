// semmap eval-declutter: a decluttered map against a simulated warehouse's truth (ground_truth/ of
// semmap simulate): the share of clutter cells removed and of structure cells kept
// (docs/methods/declutter.md, "Evaluation").
#include <cstdio>
#include <iostream>

#include <nlohmann/json.hpp>

#include "semmap/core/map_server.hpp"
#include "semmap/declutter/declutter_evaluation.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct EvalDeclutterArgs {
  std::string input_yaml, decluttered_yaml, truth_dir;
  bool json = false;
};

int run_eval_declutter(const EvalDeclutterArgs& args) {
  const OccupancyGrid input = read_map_server_yaml(args.input_yaml);
  const OccupancyGrid decluttered = read_map_server_yaml(args.decluttered_yaml);
  if (input.width != decluttered.width || input.height != decluttered.height ||
      input.resolution_m != decluttered.resolution_m || input.origin_x_m != decluttered.origin_x_m ||
      input.origin_y_m != decluttered.origin_y_m || input.origin_yaw_rad != decluttered.origin_yaw_rad) {
    std::cerr << "semmap eval-declutter: --decluttered " << args.decluttered_yaml << " is not of --input "
              << args.input_yaml << "'s geometry (size, resolution, origin)\n";
    return 2;
  }
  const OccupancyGrid structure = read_map_server_yaml(args.truth_dir + "/structure.yaml");
  const OccupancyGrid goods = read_map_server_yaml(args.truth_dir + "/rack_goods.yaml");
  const OccupancyGrid clutter = read_map_server_yaml(args.truth_dir + "/clutter.yaml");
  const declutter::DeclutterEvaluation e = declutter::evaluate_declutter(input, decluttered, structure, goods, clutter);
  if (args.json) {
    nlohmann::ordered_json j;
    j["structure_cells"] = e.structure_cells;
    j["structure_kept"] = e.structure_kept;
    j["structure_kept_share"] = e.structure_kept_share();
    j["goods_cells"] = e.goods_cells;
    j["goods_removed"] = e.goods_removed;
    j["goods_removed_share"] = e.goods_removed_share();
    j["clutter_cells"] = e.clutter_cells;
    j["clutter_removed"] = e.clutter_removed;
    j["clutter_removed_share"] = e.clutter_removed_share();
    j["other_cells"] = e.other_cells;
    j["other_removed"] = e.other_removed;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("structure kept: %.1f %% (%zu of %zu occupied cells on walls, rack poles and beams)\n",
              100 * e.structure_kept_share(), e.structure_kept, e.structure_cells);
  std::printf("goods on racks removed: %.1f %% (%zu of %zu occupied cells)\n", 100 * e.goods_removed_share(),
              e.goods_removed, e.goods_cells);
  std::printf("clutter removed: %.1f %% (%zu of %zu occupied cells on clutter)\n", 100 * e.clutter_removed_share(),
              e.clutter_removed, e.clutter_cells);
  std::printf("other occupied cells (pole-like, people, noise): %zu, %zu removed\n", e.other_cells, e.other_removed);
  return 0;
}

}  // namespace

Tool add_eval_declutter(CLI::App& app) {
  auto* command = app.add_subcommand("eval-declutter", "a decluttered map against a simulated warehouse's truth");
  auto args = std::make_shared<EvalDeclutterArgs>();
  command->add_option("--input", args->input_yaml, "the map given to semmap declutter (truth frame)")->required();
  command->add_option("--decluttered", args->decluttered_yaml, "semmap declutter's decluttered.yaml")->required();
  command->add_option("--truth", args->truth_dir, "the simulator's ground_truth/ folder")->required();
  command->add_flag("--json", args->json, "one JSON object");
  return {command, [=] { return run_eval_declutter(*args); }};
}

}  // namespace semmap::tools
