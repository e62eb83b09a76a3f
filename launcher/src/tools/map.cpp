// semmap map: lidar odometry and the keyframe pose graph over recorded scans, offline.
// Writes DIR/trajectory.tum (every scan, map frame), keyframes.tum + keyframes/NNNNNN.pcd (each
// keyframe's cloud, sensor frame), odometry.tum (lidar odometry alone), graph.g2o, map.pcd and map.png (docs/formats.md, "semmap map output").
#include <cstdio>
#include <filesystem>
#include <iostream>

#include "semmap/core/g2o.hpp"
#include "semmap/core/map_keyframes.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/mapping/map_render.hpp"
#include "semmap/mapping/offline_mapper.hpp"
#include "semmap/mapping/scan_sources.hpp"
#include "semmap/mapping/mapping_params.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct MapArgs {
  std::string scans_dir, odometry_tum, carmen_log, kitti_dir, out_dir, params_file;
  double rate_hz = 10.0;
  double carmen_max_range_m = 50.0;
  bool no_loop_closure = false;
};

int map(const MapArgs& args) {
  const int inputs = !args.scans_dir.empty() + !args.carmen_log.empty() + !args.kitti_dir.empty();
  if (inputs != 1) {
    std::cerr << "semmap map: give exactly one of --scans DIR, --carmen LOG or --kitti DIR\n";
    return 2;
  }
  if (!args.odometry_tum.empty() && args.scans_dir.empty()) {
    std::cerr << "semmap map: --odometry goes with --scans\n";
    return 2;
  }
  check_outputs({{"--scans", args.scans_dir}, {"--odometry", args.odometry_tum}, {"--carmen", args.carmen_log},
                 {"--kitti", args.kitti_dir}, {"--params", args.params_file}},
                {{"--out", args.out_dir, true}});
  std::unique_ptr<mapping::ScanSource> source;
  if (!args.scans_dir.empty()) source = mapping::open_scan_directory(args.scans_dir, args.odometry_tum, args.rate_hz);
  if (!args.carmen_log.empty()) source = mapping::open_carmen(args.carmen_log, args.carmen_max_range_m);
  if (!args.kitti_dir.empty()) source = mapping::open_kitti(args.kitti_dir);

  mapping::MappingOptions options = source->planar() ? mapping::planar_laser_defaults() : mapping::MappingOptions{};
  if (!args.params_file.empty()) mapping::read_mapping_params(args.params_file, options);
  if (args.no_loop_closure) options.graph.loop_closure.enabled = false;
  std::cerr << "semmap map: " << source->description() << (source->planar() ? " (2D: SE(2) registration and graph)" : "")
            << (args.no_loop_closure ? ", loop closure off" : "") << "\n";
  for (const std::string& warning : source->warnings()) std::cerr << "semmap map: warning: " << warning << "\n";

  std::size_t last_percent = 0;
  const mapping::MappingResult result = mapping::run_mapping(*source, options, [&](std::size_t i, std::size_t n) {
    const std::size_t percent = 100 * i / n;
    if (percent >= last_percent + 10 || i == n) {
      last_percent = percent;
      std::cerr << "semmap map: " << percent << "% (" << i << " of " << n << " scans)\n";
    }
  });
  if (result.keyframe_poses.empty()) {
    std::cerr << "semmap map: no scan had points in range; nothing to map\n";
    return 1;
  }

  OutputStage stage(args.out_dir);  // every file appears at the end, or none
  write_tum(stage.path("trajectory.tum"), result.scan_poses);
  write_map_keyframes(stage.staging_dir(), {result.keyframe_poses, result.keyframe_clouds});
  write_tum(stage.path("odometry.tum"), result.odometry_poses);
  write_g2o(stage.path("graph.g2o"), result.graph);
  write_pcd(stage.path("map.pcd"), result.map);
  std::vector<mapping::LoopLine> loops;
  for (const auto& a : result.loop_closure_attempts) {
    if (!a.accepted) continue;
    loops.push_back({result.keyframe_poses[a.old_keyframe].T_frame_body.translation(),
                     result.keyframe_poses[a.new_keyframe].T_frame_body.translation()});
  }
  mapping::write_map_png(stage.path("map.png"), result.map, result.scan_poses, result.keyframe_poses, loops);
  stage.commit();

  const double odometry_rate = result.odometry_ms_total > 0 ? 1000.0 * static_cast<double>(result.scans) / result.odometry_ms_total : 0.0;
  std::printf("%zu scans (%zu not registered), %zu keyframes, %zu loop closures accepted of %zu tried\n", result.scans,
              result.scans_not_registered, result.keyframe_poses.size(), result.loop_closures,
              result.loop_closure_attempts.size());
  std::printf("odometry %.1f s (%.1f scans/s), pose graph %.1f s; map %zu points\n", result.odometry_ms_total / 1000.0,
              odometry_rate, result.graph_ms_total / 1000.0, result.map.size());
  std::printf("wrote trajectory.tum, keyframes.tum, keyframes/, odometry.tum, graph.g2o, map.pcd, map.png to %s\n", args.out_dir.c_str());
  if (options.graph.loop_closure.enabled) std::printf("loop closures: %s\n", result.loop_closure_counts.summary().c_str());
  if (options.hypotheses.max_hypotheses > 1) std::printf("odometry hypotheses: %s\n", result.hypothesis_counts.summary().c_str());
  if (!result.weakest_matches.empty()) {
    // Where the odometry is most likely wrong: a user looks there first (map.png, trajectory.tum).
    std::printf("scan matching: %zu scans scored below %.1f, %zu D2D refinements dropped; weakest:", result.weak_matches,
                mapping::MappingResult::kWeakMatchScore, result.d2d_rejected);
    for (const auto& [index, score] : result.weakest_matches) std::printf(" scan %zu (%.2f)", index, score);
    std::printf("\n");
  }
  return 0;
}

}  // namespace

Tool add_map(CLI::App& app) {
  auto* command = app.add_subcommand("map", "build a map offline: lidar odometry + pose graph with loop closure");
  auto args = std::make_shared<MapArgs>();
  command->add_option("--scans", args->scans_dir, "directory of .pcd/.ply scans (sensor frame), in name order");
  command->add_option("--odometry", args->odometry_tum, "with --scans: TUM file, one wheel-odometry pose per scan (stamps + prior)");
  command->add_option("--rate", args->rate_hz, "with --scans and no --odometry: scans per second")->capture_default_str();
  command->add_option("--carmen", args->carmen_log, "CARMEN log (.log or .log.gz): FLASER ranges only");
  command->add_option("--carmen-max-range", args->carmen_max_range_m, "CARMEN readings at or beyond this are no-returns, m")
      ->capture_default_str();
  command->add_option("--kitti", args->kitti_dir, "KITTI odometry sequence directory (velodyne/*.bin, times.txt)");
  command->add_option("--out", args->out_dir, "output directory")->required();
  command->add_option("--params", args->params_file,
                      "YAML with odometry: {...} and pose_graph: {...} (the components' params) and map_voxel_m");
  command->add_flag("--no-loop-closure", args->no_loop_closure, "odometry and keyframes only");
  return {command, [=] { return map(*args); }};
}

}  // namespace semmap::tools
