// semmap eval-storage: suggested storage (storage_mask.yaml) against a simulated warehouse's truth
// (ground_truth/ and people/tracks.csv of semmap simulate): storage on racks or walls, on clutter,
// where the people walked, and the share that is truly free and quiet (docs/methods/storage.md).
#include <cmath>
#include <cstdio>
#include <iostream>
#include <vector>

#include <nlohmann/json.hpp>

#include "semmap/core/map_server.hpp"
#include "semmap/core/people_tracks.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/storage/storage_finder.hpp"
#include "semmap/storage/storage_evaluation.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct EvalStorageArgs {
  std::string storage_yaml, truth_dir, tracks_csv, poses_tum;
  double flow_halfwidth_m = 0.5;
  double path_distance_m = 1.0;
  double robot_radius_m = storage::StorageOptions{}.robot_radius_m;
  bool json = false;
};

int run_eval_storage(const EvalStorageArgs& args) {
  if (!(args.flow_halfwidth_m >= 0)) {
    std::cerr << "semmap eval-storage: --flow-halfwidth: must be >= 0\n";
    return 2;
  }
  const OccupancyGrid storage_mask = read_map_server_yaml(args.storage_yaml);
  const OccupancyGrid truth = read_map_server_yaml(args.truth_dir + "/map.yaml");
  const OccupancyGrid structure = read_map_server_yaml(args.truth_dir + "/structure.yaml");
  const OccupancyGrid goods = read_map_server_yaml(args.truth_dir + "/rack_goods.yaml");
  const OccupancyGrid clutter = read_map_server_yaml(args.truth_dir + "/clutter.yaml");
  std::vector<Eigen::Vector2d> people_m;
  for (const PersonObservation& o : read_thor_csv(args.tracks_csv)) people_m.emplace_back(o.x_m, o.y_m);
  const storage::StorageEvaluation e =
      storage::evaluate_storage(storage_mask, truth, structure, goods, clutter, people_m, args.flow_halfwidth_m);
  std::vector<std::vector<Eigen::Vector2d>> paths;
  if (!args.poses_tum.empty()) {
    paths.emplace_back();
    for (const PoseStamped& pose : read_tum(args.poses_tum)) paths.back().push_back(pose.T_frame_body.translation().head<2>());
  }
  const storage::StorageBlockingEvaluation b =
      storage::evaluate_storage_blocking(storage_mask, truth, paths, args.path_distance_m, args.robot_radius_m);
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
    j["near_path_m2"] = paths.empty() ? nlohmann::json() : nlohmann::json(b.near_path_m2);
    j["reachable_m2"] = b.reachability.reachable_before_m2;
    j["reachable_with_storage_m2"] = b.reachability.reachable_after_m2;
    j["cut_off_m2"] = b.reachability.cut_off_m2;
    std::printf("%s\n", j.dump().c_str());
    return 0;
  }
  std::printf("storage %.1f m2: on racks or walls %.2f m2, on clutter %.2f m2, where people walked (within %.2f m) %.2f m2, "
              "outside the halls %.2f m2\n",
              e.storage_cells * a, e.on_structure * a, e.on_clutter * a, args.flow_halfwidth_m, e.on_flow * a,
              e.unknown_in_truth * a);
  std::printf("free and quiet: %.1f %%; nearest walked cell %.2f m, nearest structure %.2f m\n",
              100.0 * e.free_and_quiet_share(), e.min_distance_to_flow_m, e.min_distance_to_structure_m);
  if (!paths.empty()) std::printf("within %.2f m of the driven path: %.2f m2\n", args.path_distance_m, b.near_path_m2);
  std::printf("reachable by a robot of %.2f m radius: %.1f m2, %.1f m2 with the storage; cut off %.2f m2\n", args.robot_radius_m,
              b.reachability.reachable_before_m2, b.reachability.reachable_after_m2, b.reachability.cut_off_m2);
  return 0;
}

}  // namespace

Tool add_eval_storage(CLI::App& app) {
  auto* command = app.add_subcommand("eval-storage", "suggested storage against a simulated warehouse's truth");
  auto args = std::make_shared<EvalStorageArgs>();
  command->add_option("storage", args->storage_yaml, "storage_mask.yaml (semmap storage), in the truth's frame")->required();
  command->add_option("--truth", args->truth_dir, "the simulator's ground_truth/ folder")->required();
  command->add_option("--tracks", args->tracks_csv, "the simulator's people/tracks.csv (every walker's true positions)")
      ->required();
  command->add_option("--flow-halfwidth", args->flow_halfwidth_m, "floor this close to a walker's position counts as walked on, m")
      ->capture_default_str();
  command->add_option("--poses", args->poses_tum, "the robot's true poses (the simulator's poses.tum): storage near its path");
  command->add_option("--path-distance", args->path_distance_m, "storage this close to the driven path counts, m")
      ->capture_default_str();
  command->add_option("--robot-radius", args->robot_radius_m, "the reachability check's disc robot, m")->capture_default_str();
  command->add_flag("--json", args->json, "one JSON object");
  return {command, [=] { return run_eval_storage(*args); }};
}

}  // namespace semmap::tools
