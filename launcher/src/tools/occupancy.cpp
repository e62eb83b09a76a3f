// semmap occupancy: the 3D voxel occupancy and the 2D navigation map from the output folder of
// `semmap map` (keyframes.tum + keyframes/NNNNNN.pcd). Writes DIR/occupancy.yaml + .pgm
// (map_server), occupancy.png, occupied_voxels.pcd and occupancy.json (docs/formats.md).
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>

#include <nlohmann/json.hpp>

#include "semmap/core/map_keyframes.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/mapping/trajectory_metrics.hpp"
#include "semmap/occupancy/map_comparison.hpp"
#include "semmap/occupancy/occupancy_mapper.hpp"
#include "semmap/occupancy/occupancy_params.hpp"
#include "semmap/occupancy/occupancy_render.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct OccupancyArgs {
  std::string map_dir, out_dir, params_file, truth_yaml, align_to_tum;
  std::optional<double> h_min_m, h_max_m, resolution_m, sensor_height_m;
  int png_size = 4000;
};

PointCloud occupied_voxels(const occupancy::VoxelOccupancyMap& map, double probability) {
  PointCloud cloud;
  cloud.frame_id = "map";
  const Eigen::Vector3i& size = map.size();
  for (int z = 0; z < size.z(); ++z) {
    for (int y = 0; y < size.y(); ++y) {
      for (int x = 0; x < size.x(); ++x) {
        const std::size_t i = map.index({x, y, z});
        if (map.observed(i) && map.probability(i) >= probability) {
          cloud.points.push_back(map.voxel_centre_m({x, y, z}).cast<float>());
        }
      }
    }
  }
  return cloud;
}

int run_occupancy(const OccupancyArgs& args) {
  check_outputs({{"--map-dir", args.map_dir}, {"--params", args.params_file}, {"--truth", args.truth_yaml},
                 {"--align-to", args.align_to_tum}},
                {{"--out", args.out_dir, true}});
  occupancy::OccupancyOptions options;
  if (!args.params_file.empty()) {
    const config::Node root = config::Node::load_file(args.params_file);
    occupancy::read_occupancy_options(root, options);
    root.check_all_keys_used();
  }
  if (args.resolution_m) options.resolution_m = *args.resolution_m;
  if (args.h_min_m) options.band.h_min_m = *args.h_min_m;
  if (args.h_max_m) options.band.h_max_m = *args.h_max_m;
  if (args.sensor_height_m) options.sensor_height_m = *args.sensor_height_m;
  if (options.band.h_min_m >= options.band.h_max_m) {
    std::cerr << "semmap occupancy: --h-min (" << options.band.h_min_m << " m) must be below --h-max ("
              << options.band.h_max_m << " m)\n";
    return 2;
  }
  if (auto e = options.Validate()) {
    const std::string flag = e->field == "h_min_m" ? "--h-min" : e->field == "h_max_m" ? "--h-max"
                           : e->field == "resolution_m" ? "--resolution" : e->field == "sensor_height_m" ? "--sensor-height"
                           : e->field;
    std::cerr << "semmap occupancy: " << flag << ": " << e->rule << "\n";
    return 2;
  }

  MapKeyframes keyframes = read_map_keyframes(args.map_dir);
  if (keyframes.poses_map.empty()) {
    std::cerr << "semmap occupancy: " << args.map_dir << "/keyframes.tum has no keyframes\n";
    return 2;
  }
  if (!args.align_to_tum.empty()) {
    // The map frame is the first keyframe's sensor; a reference map (the simulator's truth) has
    // its own. Align the keyframe positions to the reference trajectory's by a turn about z and a
    // shift (a full 3D fit over a flat route would tilt the floor).
    const Trajectory reference = read_tum(args.align_to_tum);
    const Eigen::Isometry3d T_reference_map = mapping::planar_alignment(keyframes.poses_map, reference);
    for (auto& pose : keyframes.poses_map) pose.T_frame_body = T_reference_map * pose.T_frame_body;
    const mapping::AbsoluteError ate = mapping::absolute_trajectory_error(keyframes.poses_map, reference);
    std::cerr << "semmap occupancy: aligned to " << args.align_to_tum << " (keyframe ATE " << ate.translation_m.rmse
              << " m over " << ate.translation_m.count << " keyframes)\n";
  }
  occupancy::OccupancyMapper mapper(options);
  std::size_t total_points = 0;
  for (std::size_t i = 0; i < keyframes.clouds.size(); ++i) {
    const PointCloud& cloud = keyframes.clouds[i];
    const auto bad = static_cast<std::size_t>(std::count_if(cloud.points.begin(), cloud.points.end(),
                                                            [](const Eigen::Vector3f& p) { return !p.allFinite(); }));
    if (bad > 0) {
      std::cerr << "semmap occupancy: " << args.map_dir << "/keyframes/" << keyframe_cloud_name(i) << ": " << bad
                << " point(s) with NaN or infinite coordinates, skipped\n";
    }
    total_points += cloud.size();
    mapper.add_keyframe(keyframes.poses_map[i].stamp_ns, cloud, keyframes.poses_map[i].T_frame_body);
  }
  std::cerr << "semmap occupancy: raytracing " << keyframes.clouds.size() << " keyframes (" << total_points
            << " points) at " << options.resolution_m << " m\n";
  occupancy::OccupancyUpdate update;
  try {
    update = mapper.update();
  } catch (const occupancy::MapTooLarge& e) {
    std::cerr << "semmap occupancy: " << e.what() << "\n";
    return 2;
  }
  const occupancy::VoxelOccupancyMap& voxels = *mapper.voxels();
  // The mapper's grid has room to grow on every side; the saved map holds the known part.
  const OccupancyGrid grid = cropped_to_known(mapper.grid());

  OutputStage stage(args.out_dir);  // every file appears at the end, or none
  write_map_server(stage.path("occupancy.yaml"), grid);
  occupancy::write_occupancy_png(stage.path("occupancy.png"), grid, mapper.keyframe_poses(), args.png_size);
  write_pcd(stage.path("occupied_voxels.pcd"), occupied_voxels(voxels, options.band.occupied_probability));

  std::size_t free = 0, occupied = 0;
  for (const auto c : grid.cells) {
    free += c == OccupancyGrid::kFree;
    occupied += c == OccupancyGrid::kOccupied;
  }
  const double rays_per_s = update.time_ms > 0 ? 1000.0 * static_cast<double>(update.rays.rays) / update.time_ms : 0.0;
  nlohmann::ordered_json summary;
  summary["keyframes"] = keyframes.clouds.size();
  summary["resolution_m"] = options.resolution_m;
  summary["band_m"] = {options.band.h_min_m, options.band.h_max_m};
  summary["planar"] = mapper.planar();
  if (mapper.ground()) {
    const auto& g = *mapper.ground();
    float bend = 0.0f;
    for (float c : g.correction_m) bend = std::max(bend, std::abs(c));
    summary["floor"] = {{"normal_up", {g.plane.normal_up.x(), g.plane.normal_up.y(), g.plane.normal_up.z()}},
                        {"offset_m", g.plane.offset_m},
                        {"inliers", g.plane.inliers},
                        {"tile_m", g.tile_m},
                        {"largest_tile_correction_m", bend},
                        {"estimated", !options.sensor_height_m.has_value()}};
    summary["sensor_height_m"] = *mapper.sensor_height_m();
  }
  summary["grid"] = {{"width", grid.width}, {"height", grid.height}, {"origin_m", {grid.origin_x_m, grid.origin_y_m}},
                     {"free_cells", free}, {"occupied_cells", occupied},
                     {"unknown_cells", grid.cells.size() - free - occupied}};
  summary["voxels"] = {{"size", {voxels.size().x(), voxels.size().y(), voxels.size().z()}}, {"bytes", voxels.bytes()}};
  summary["rays"] = {{"traced", update.rays.rays}, {"hits", update.rays.hits}, {"cut", update.rays.cut_rays},
                     {"not_finite", update.rays.invalid_points}};
  summary["time_ms"] = update.time_ms;
  summary["rays_per_s"] = rays_per_s;

  std::printf("%zu keyframes, %zu rays in %.0f ms (%.2f M rays/s)\n", keyframes.clouds.size(), update.rays.rays,
              update.time_ms, rays_per_s / 1e6);
  if (mapper.planar()) {
    std::printf("planar data (a 2D laser): one layer, no floor\n");
  } else {
    std::printf("floor %s: sensor %.3f m above it; band %.2f..%.2f m\n",
                options.sensor_height_m ? "given" : "estimated", *mapper.sensor_height_m(), options.band.h_min_m,
                options.band.h_max_m);
  }
  std::printf("2D map %d x %d cells at %.3f m: %zu free, %zu occupied, %zu unknown\n", grid.width, grid.height,
              grid.resolution_m, free, occupied, grid.cells.size() - free - occupied);

  if (!args.truth_yaml.empty()) {
    const OccupancyGrid truth = read_map_server_yaml(args.truth_yaml);
    const occupancy::MapAgreement a = occupancy::compare_maps(grid, truth);
    occupancy::write_comparison_png(stage.path("comparison.png"), grid, truth, args.png_size);
    summary["truth"] = {{"map", args.truth_yaml}, {"compared_cells", a.compared}, {"accuracy", a.accuracy()},
                        {"accuracy_within_one_cell", a.accuracy_within_one_cell()},
                        {"free_as_occupied", a.free_as_occupied}, {"occupied_as_free", a.occupied_as_free},
                        {"unknown_in_truth", a.unknown_in_reference}};
    std::printf("against %s: %.2f%% of %zu cells agree (%zu free as occupied, %zu occupied as free); %.2f%% within one cell\n",
                args.truth_yaml.c_str(), 100.0 * a.accuracy(), a.compared, a.free_as_occupied, a.occupied_as_free,
                100.0 * a.accuracy_within_one_cell());
  }
  {
    std::ofstream json(stage.path("occupancy.json"));
    json << summary.dump(2) << "\n";
    if (!json.flush()) throw std::runtime_error(args.out_dir + "/occupancy.json: write failed");
  }
  stage.commit();
  std::printf("wrote occupancy.yaml, occupancy.pgm, occupancy.png, occupied_voxels.pcd, occupancy.json%s to %s\n",
              args.truth_yaml.empty() ? "" : ", comparison.png", args.out_dir.c_str());
  return 0;
}

}  // namespace

Tool add_occupancy(CLI::App& app) {
  auto* command = app.add_subcommand("occupancy", "3D occupancy and the 2D navigation map from the output of semmap map");
  auto args = std::make_shared<OccupancyArgs>();
  command->add_option("--map-dir", args->map_dir, "output folder of semmap map (keyframes.tum, keyframes/)")->required();
  command->add_option("--out", args->out_dir, "output directory")->required();
  command->add_option("--h-min", args->h_min_m, "bottom of the height band above the floor, m (default 0.1)");
  command->add_option("--h-max", args->h_max_m, "top of the height band above the floor, m (default 2.0)");
  command->add_option("--resolution", args->resolution_m, "voxel and cell size, m (default 0.1)");
  command->add_option("--sensor-height", args->sensor_height_m,
                      "the lidar's height above a level floor, m (default: the floor is estimated)");
  command->add_option("--png-size", args->png_size, "the PNGs' longest side at most this many pixels (cells are 1 to 4 pixels)")
      ->capture_default_str()
      ->check(CLI::Range(16, 100000));
  command->add_option("--params", args->params_file, "YAML with the occupancy component's params (docs/configuration.md)");
  command->add_option("--truth", args->truth_yaml, "a map_server YAML to compare with (e.g. the simulator's ground truth)");
  command->add_option("--align-to", args->align_to_tum,
                      "TUM trajectory whose frame the map is put in, aligned by the keyframe positions (with --truth)");
  return {command, [=] { return run_occupancy(*args); }};
}

}  // namespace semmap::tools
