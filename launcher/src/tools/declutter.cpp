// semmap declutter: ROSE clutter removal on a map_server map (docs/methods/declutter.md), writing
// the decluttered map, the score, removed.png and rose.json into --out (docs/formats.md).
#include <cmath>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/declutter/declutter.hpp"
#include "semmap/declutter/declutter_outputs.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct DeclutterArgs {
  std::string map_path, out_dir;
  std::optional<std::string> threshold;  // not given: RoseOptions' default (the fixed filter_level)
  double occupied_thresh = -1;  // < 0: the YAML's
};

// "auto" or a number in [0, 1]; nullopt for anything else.
std::optional<std::optional<double>> parse_threshold(const std::string& text) {
  if (text == "auto") return std::optional<double>{};
  try {
    std::size_t used = 0;
    const double v = std::stod(text, &used);
    if (used != text.size() || !std::isfinite(v) || v < 0 || v > 1) return std::nullopt;
    return std::optional<double>{v};
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

OccupancyGrid read_map(const DeclutterArgs& args) {
  if (args.occupied_thresh < 0) return read_map_server_yaml(args.map_path);
  // A fifo, a device or a huge file is refused naming it (read_bounded_file throws ParseError).
  MapMetadata metadata = parse_map_metadata(read_bounded_file(args.map_path, cli_limits()), args.map_path);
  metadata.occupied_thresh = args.occupied_thresh;
  return to_occupancy_grid(read_map_image(metadata.image_path), metadata);
}

int run_declutter(const DeclutterArgs& args) {
  check_outputs({{"map", args.map_path}}, {{"--out", args.out_dir, true}});
  const auto threshold = args.threshold ? parse_threshold(*args.threshold)
                                        : std::optional<std::optional<double>>{declutter::RoseOptions{}.filter_level};
  if (!threshold) {
    std::cerr << "semmap declutter: --threshold: expected auto or a number in [0, 1] (got '" << *args.threshold << "')\n";
    return 2;
  }
  if (args.occupied_thresh >= 0 && args.occupied_thresh > 1) {
    std::cerr << "semmap declutter: --occupied-thresh: must be in [0, 1] (got " << args.occupied_thresh << ")\n";
    return 2;
  }
  const OccupancyGrid grid = read_map(args);
  if (grid.width == 0 || grid.height == 0) {
    std::cerr << "semmap declutter: " << args.map_path << ": the map is empty (" << grid.width << " x " << grid.height
              << " cells)\n";
    return 2;
  }
  declutter::RoseOptions options;
  options.automatic_threshold = !threshold->has_value();
  if (threshold->has_value()) options.filter_level = **threshold;
  const declutter::DeclutterResult r = declutter::declutter(grid, options);
  if (r.status == declutter::DeclutterStatus::kNoOccupiedCells) {
    std::size_t unknown = 0;
    for (auto c : grid.cells) unknown += c == OccupancyGrid::kUnknown;
    std::cerr << "semmap declutter: " << args.map_path << ": no occupied cells to declutter (" << grid.cells.size()
              << " cells, " << unknown << " unknown" << (unknown == grid.cells.size() ? ": the map is all unknown" : "")
              << "; occupied means >= " << options.occupied_min_percent << " %, see the YAML's occupied_thresh or --occupied-thresh)\n";
    return 2;
  }
  if (r.status == declutter::DeclutterStatus::kNoDominantDirections) {
    std::cerr << "semmap declutter: note: " << args.map_path << ": no dominant directions found; nothing removed\n";
  }
  {
    OutputStage stage(args.out_dir);  // every file appears at the end, or none
    declutter::write_declutter_outputs(stage.staging_dir(), grid, r, options);
    stage.commit();
  }

  std::printf("%s: %d x %d cells @ %.3f m, %zu occupied\n", args.map_path.c_str(), grid.width, grid.height,
              grid.resolution_m, r.occupied_cells);
  std::printf("directions (map frame, deg):");
  for (double d : r.directions_rad) std::printf(" %.2f", d * 180.0 / M_PI);
  std::printf("%s\n", r.directions_rad.empty() ? " none" : "");
  std::printf("threshold %.3f (%s); removed %zu cells (%.1f %% of occupied); %.0f ms\n", r.threshold,
              r.threshold_automatic ? "automatic" : "fixed", r.removed_cells,
              100.0 * double(r.removed_cells) / double(r.occupied_cells), r.timings.total_ms);
  std::printf("wrote %s/decluttered.yaml (+ .pgm), score.png, score.pgm, removed.png, rose.json\n", args.out_dir.c_str());
  return 0;
}

}  // namespace

Tool add_declutter(CLI::App& app) {
  auto* command = app.add_subcommand("declutter", "remove clutter from a 2D map by its dominant directions (ROSE)");
  auto args = std::make_shared<DeclutterArgs>();
  command->add_option("map", args->map_path, "map_server YAML (its image beside it)")->required();
  command->add_option("--out", args->out_dir, "folder to write decluttered.yaml/.pgm, score.png/.pgm, removed.png, rose.json")
      ->required();
  command->add_option("--threshold", args->threshold,
                      "a fixed score threshold in [0, 1] (default " + std::to_string(declutter::RoseOptions{}.filter_level).substr(0, 4) +
                          "), or auto (the Gaussian mixture)");
  command->add_option("--occupied-thresh", args->occupied_thresh,
                      "read the map with this occupied_thresh instead of the YAML's (e.g. 0.65 for arla_state.yaml)");
  return {command, [=] { return run_declutter(*args); }};
}

}  // namespace semmap::tools
