// semmap storage: suggested places for temporary pallet storage (docs/methods/storage.md) from a
// decluttered map, optionally a CLiFF-map (people's flow) and pick-slots; writes storage.json,
// storage.geojson, storage_mask.yaml + .pgm and storage.png (docs/formats.md, "Storage").
#include <cstdio>
#include <iostream>
#include <string>
#include <utility>
#include <vector>

#include "semmap/core/map_server.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/flow/cliff_map.hpp"
#include "semmap/storage/storage_finder.hpp"
#include "semmap/storage/storage_output.hpp"
#include "semmap/storage/storage_render.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct StorageArgs {
  std::string map_yaml, flow_csv, slots_json, out_dir;
  std::vector<std::string> poses_tum;  // driven paths, in the map's frame
  storage::StorageOptions options;
  double busy_percent = 10.0;
  int png_size = 3000;
};

int run_storage(StorageArgs args) {
  std::vector<NamedPath> inputs = {{"--map", args.map_yaml}, {"--flow", args.flow_csv},
                                                              {"--slots", args.slots_json}};
  for (const std::string& poses : args.poses_tum) inputs.emplace_back("--poses", poses);
  check_outputs(inputs, {{"--out", args.out_dir, true}});
  args.options.busy_share = args.busy_percent / 100.0;
  if (auto e = args.options.Validate()) {
    const std::string flag = e->field == "busy_share" ? "--busy-percent" : e->field == "clearance_m" ? "--clearance"
                           : e->field == "slot_access_m" ? "--slot-access" : e->field == "min_region_area_m2" ? "--min-area"
                           : e->field == "open_floor_width_m" ? "--open-floor-width" : e->field == "path_clearance_m" ? "--path-clearance"
                           : e->field == "robot_radius_m" ? "--robot-radius" : e->field == "min_cut_off_area_m2" ? "--min-cut-off"
                           : e->field;
    std::cerr << "semmap storage: " << flag << ": " << e->rule << "\n";
    return 2;
  }
  const OccupancyGrid map = read_map_server_yaml(args.map_yaml);
  if (map.width == 0 || map.height == 0) {
    std::cerr << "semmap storage: " << args.map_yaml << ": the map has no cells\n";
    return 2;
  }
  std::optional<storage::FlowInput> flow;
  if (!args.flow_csv.empty()) {
    const flow::CliffMap cliff = flow::read_cliff_csv(args.flow_csv);
    flow = storage::flow_input(cliff);
    std::printf("flow %s: %zu locations, %.2f m grid\n", args.flow_csv.c_str(), cliff.locations.size(), flow->cell_m);
  }
  std::vector<PickSlot> slots;
  if (!args.slots_json.empty()) slots = read_pick_slots(args.slots_json);

  std::vector<storage::RobotPath> paths;
  for (const std::string& poses : args.poses_tum) {
    storage::RobotPath path;
    for (const PoseStamped& pose : read_tum(poses)) path.push_back(pose.T_frame_body.translation().head<2>());
    std::printf("poses %s: %zu\n", poses.c_str(), path.size());
    paths.push_back(std::move(path));
  }

  const storage::StorageResult result =
      storage::find_storage(map, flow, slots, args.options, default_resource_limits(), paths);
  for (const std::string& note : result.notes) std::cerr << "semmap storage: note: " << note << "\n";
  OutputStage stage(args.out_dir);  // every file appears at the end, or none
  storage::write_storage(stage.staging_dir(), result, args.options);
  storage::write_storage_png(stage.path("storage.png"), map, result, args.png_size);
  stage.commit();
  std::printf("%zu storage regions, %.1f m2 of %.1f m2 traversable", result.regions.size(), result.storage_area_m2,
              result.traversable_area_m2);
  if (result.used_flow) {
    std::printf("; busy: %.1f m2 (intensity >= %.3g, top %.0f %%)", result.busy_area_m2, result.busy_intensity_threshold,
                args.busy_percent);
  }
  std::printf("\n");
  std::printf("kept clear: %.1f m2 within %.1f m of the robots' paths, %.1f m2 of aisles and corridors (free floor narrower than %.1f m)\n",
              result.path_area_m2, args.options.path_clearance_m, result.corridor_area_m2, args.options.open_floor_width_m);
  std::printf("reachable by a robot of %.2f m radius: %.1f m2, %.1f m2 with every region stored; %zu tiles left free that would cut floor off\n",
              args.options.robot_radius_m, result.reachable_area_m2, result.reachable_with_storage_m2,
              result.tiles_dropped_for_reachability);
  for (const storage::StorageRegion& r : result.regions) {
    std::printf("  region %d: %.1f m2 around (%.2f, %.2f) m\n", r.id, r.area_m2, r.centroid_m.x(), r.centroid_m.y());
  }
  std::printf("wrote %s/storage.json, storage.geojson, storage_mask.yaml + .pgm, storage.png\n", args.out_dir.c_str());
  return 0;
}

}  // namespace

Tool add_storage(CLI::App& app) {
  auto* command = app.add_subcommand("storage", "suggest places for temporary pallet storage (free, clear, quiet)");
  auto args = std::make_shared<StorageArgs>();
  command->add_option("--map", args->map_yaml, "decluttered map (map_server YAML), e.g. semmap declutter's decluttered.yaml")
      ->required();
  command->add_option("--flow", args->flow_csv, "CLiFF-map CSV (semmap flow); without it, traversability alone");
  command->add_option("--slots", args->slots_json, "pick-slot JSON (semmap shelves): the aisle in front stays clear");
  command->add_option("--out", args->out_dir, "output folder")->required();
  command->add_option("--clearance", args->options.clearance_m, "free floor kept around a pallet, m")->capture_default_str();
  command->add_option("--busy-percent", args->busy_percent, "the busiest share of the floor kept free, %")->capture_default_str();
  command->add_option("--slot-access", args->options.slot_access_m, "aisle kept clear in front of a pick-slot, m")
      ->capture_default_str();
  command->add_option("--min-area", args->options.min_region_area_m2, "smaller regions are dropped, m2")->capture_default_str();
  command->add_option("--poses", args->poses_tum,
                      "TUM trajectory a robot drove, in the map's frame (repeatable): its path is kept clear");
  command->add_option("--path-clearance", args->options.path_clearance_m, "floor kept free either side of a driven path, m")
      ->capture_default_str();
  command->add_option("--open-floor-width", args->options.open_floor_width_m,
                      "free floor narrower than this is an aisle or corridor: no storage (0: off), m")
      ->capture_default_str();
  command->add_option("--robot-radius", args->options.robot_radius_m,
                      "a region that would cut floor off from a robot of this radius is dropped, m")
      ->capture_default_str();
  command->add_option("--min-cut-off", args->options.min_cut_off_area_m2,
                      "floor cut off in pockets smaller than this does not count, m2")
      ->capture_default_str();
  command->add_option("--png-size", args->png_size, "the image's longest side at most this many pixels")->capture_default_str();
  return {command, [=] { return run_storage(*args); }};
}

}  // namespace semmap::tools
