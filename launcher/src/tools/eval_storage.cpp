// semmap eval-storage: suggested storage (storage_mask.yaml) against a simulated warehouse's truth
// (ground_truth/ of semmap simulate): storage on racks or walls, on clutter, on the people's
// walking flows, and the share that is truly free and quiet (docs/methods/storage.md).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "semmap/core/io_error.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/storage/storage_evaluation.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct EvalStorageArgs {
  std::string storage_yaml, truth_dir;
  double flow_halfwidth_m = 0.5;
  bool json = false;
};

// ground_truth/people_flows.json: {"flows": [{"path_m": [[x, y], ...], "weight": w}]}.
std::vector<storage::Polyline> read_people_flows(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw ParseError(path, 0, "cannot be read");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw ParseError(path, 0, std::string("not JSON: ") + e.what());
  }
  if (!j.contains("flows") || !j["flows"].is_array()) throw ParseError(path, 0, "key 'flows': expected an array");
  std::vector<storage::Polyline> flows;
  for (std::size_t i = 0; i < j["flows"].size(); ++i) {
    const nlohmann::json& f = j["flows"][i];
    if (!f.contains("path_m") || !f["path_m"].is_array() || f["path_m"].empty()) {
      throw ParseError(path, 0, "flows[" + std::to_string(i) + "].path_m: expected a non-empty array of [x, y]");
    }
    storage::Polyline line;
    for (const nlohmann::json& p : f["path_m"]) {
      if (!p.is_array() || p.size() != 2 || !p[0].is_number() || !p[1].is_number()) {
        throw ParseError(path, 0, "flows[" + std::to_string(i) + "].path_m: expected [x, y] numbers");
      }
      line.emplace_back(p[0].get<double>(), p[1].get<double>());
    }
    flows.push_back(std::move(line));
  }
  return flows;
}

int run_eval_storage(const EvalStorageArgs& args) {
  if (!(args.flow_halfwidth_m >= 0)) {
    std::cerr << "semmap eval-storage: --flow-halfwidth: must be >= 0\n";
    return 2;
  }
  const OccupancyGrid storage_mask = read_map_server_yaml(args.storage_yaml);
  const OccupancyGrid truth = read_map_server_yaml(args.truth_dir + "/map.yaml");
  // Racks and walls: the structure layer with the goods stored on the racks.
  OccupancyGrid structure = read_map_server_yaml(args.truth_dir + "/structure.yaml");
  const OccupancyGrid goods = read_map_server_yaml(args.truth_dir + "/rack_goods.yaml");
  if (goods.cells.size() != structure.cells.size()) {
    std::cerr << "semmap eval-storage: " << args.truth_dir << ": rack_goods.yaml and structure.yaml differ in size\n";
    return 2;
  }
  for (std::size_t i = 0; i < goods.cells.size(); ++i) {
    if (goods.cells[i] >= 65) structure.cells[i] = OccupancyGrid::kOccupied;
  }
  const OccupancyGrid clutter = read_map_server_yaml(args.truth_dir + "/clutter.yaml");
  const std::vector<storage::Polyline> flows = read_people_flows(args.truth_dir + "/people_flows.json");
  const storage::StorageEvaluation e =
      storage::evaluate_storage(storage_mask, truth, structure, clutter, flows, args.flow_halfwidth_m);
  const double a = e.cell_area_m2;
  if (args.json) {
    nlohmann::ordered_json j;
    j["storage_m2"] = e.storage_cells * a;
    j["on_structure_m2"] = e.on_structure * a;
    j["on_clutter_m2"] = e.on_clutter * a;
    j["on_flow_m2"] = e.on_flow * a;
    j["unknown_in_truth_m2"] = e.unknown_in_truth * a;
    j["free_and_quiet_share"] = e.free_and_quiet_share();
    j["min_distance_to_flow_m"] = std::isfinite(e.min_distance_to_flow_m) ? nlohmann::json(e.min_distance_to_flow_m) : nlohmann::json();
    j["min_distance_to_structure_m"] =
        std::isfinite(e.min_distance_to_structure_m) ? nlohmann::json(e.min_distance_to_structure_m) : nlohmann::json();
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("storage %.1f m2: on racks or walls %.2f m2, on clutter %.2f m2, on walking flows (within %.2f m) %.2f m2, "
              "outside the halls %.2f m2\n",
              e.storage_cells * a, e.on_structure * a, e.on_clutter * a, args.flow_halfwidth_m, e.on_flow * a,
              e.unknown_in_truth * a);
  std::printf("free and quiet: %.1f %%; nearest walking flow %.2f m, nearest structure %.2f m\n",
              100.0 * e.free_and_quiet_share(), e.min_distance_to_flow_m, e.min_distance_to_structure_m);
  return 0;
}

}  // namespace

Tool add_eval_storage(CLI::App& app) {
  auto* command = app.add_subcommand("eval-storage", "suggested storage against a simulated warehouse's truth");
  auto args = std::make_shared<EvalStorageArgs>();
  command->add_option("storage", args->storage_yaml, "storage_mask.yaml (semmap storage), in the truth's frame")->required();
  command->add_option("--truth", args->truth_dir, "the simulator's ground_truth/ folder")->required();
  command->add_option("--flow-halfwidth", args->flow_halfwidth_m, "a walking flow covers this far from its path, m")
      ->capture_default_str();
  command->add_flag("--json", args->json, "one JSON object");
  return {command, [=] { return run_eval_storage(*args); }};
}

}  // namespace semmap::tools
