// semmap flow: a CLiFF-map (docs/methods/flow.md) from tracked people (THÖR CSV or ETH obsmat.txt),
// written as the reference's CSV (docs/formats.md) and, with --png, an arrows image.
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "semmap/core/bounded_file.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/people_detections.hpp"
#include "semmap/core/people_tracks.hpp"
#include "semmap/core/text_fields.hpp"
#include "semmap/flow/build_cliff_map.hpp"
#include "semmap/flow/cliff_render.hpp"
#include "semmap/flow/track_detections.hpp"
#include "tool_outputs.hpp"
#include "tool.hpp"

namespace semmap::tools {
namespace {

struct FlowArgs {
  std::string tracks_path, out_path, png_path, map_path, format = "auto";
  double eth_fps = kEthSeqEthVideoFps;
  bool header = false;
  flow::CliffOptions options;
  flow::TrackerOptions tracker;
};

// A THÖR CSV starts with its header or with a row of 6 values; anything else is taken for detections.
// Fields are compared trimmed, as the THÖR reader trims them.
bool looks_like_thor(const std::string& content) {
  std::optional<bool> thor;  // decided by the first line that is not blank
  text::for_each_line(content, [&](std::string_view line, std::size_t) {
    if (thor) return;
    const std::vector<std::string_view> fields = text::split_commas(line);
    const char* const columns[6] = {"t", "id", "x", "y", "speed", "heading"};
    bool header = fields.size() == 6;
    for (std::size_t i = 0; header && i < 6; ++i) header = fields[i] == columns[i];
    // 6 values, or THÖR's header; a header of other columns is a detections header.
    thor = header || (fields.size() == 6 && fields[0] != "t");
  });
  return thor.value_or(true);
}

int run_flow(const FlowArgs& args) {
  check_outputs({{"tracks", args.tracks_path}, {"--map", args.map_path}},
                {{"--out", args.out_path}, {"--png", args.png_path}});
  std::string format = args.format;
  if (format == "auto") {
    const std::string name = std::filesystem::path(args.tracks_path).filename().string();
    const std::string ext = std::filesystem::path(args.tracks_path).extension().string();
    if (ext == ".csv") {
      format = looks_like_thor(read_bounded_file(args.tracks_path, cli_limits())) ? "thor" : "detections";
    } else if (ext == ".txt" && name.find("obsmat") != std::string::npos) {
      format = "eth";
    } else {
      std::cerr << "semmap flow: " << args.tracks_path
                << ": cannot tell the format from the name (expected .csv for THÖR tracks or detections, obsmat*.txt for "
                   "ETH); give --format\n";
      return 2;
    }
  }
  std::vector<PersonObservation> people;
  std::string described;
  if (format == "detections") {
    const std::vector<PersonDetection> detections = read_people_detections_csv(args.tracks_path);
    const flow::TrackedDetections tracked = flow::track_detections(detections, args.tracker);
    people = tracked.observations;
    described = std::to_string(detections.size()) + " detections of " + std::to_string(tracked.robots) + " detector" +
                (tracked.robots == 1 ? "" : "s") + " in " + std::to_string(tracked.stats.scans) + " scans, " +
                std::to_string(tracked.stats.tracks_started) + " tracks";
    if (tracked.rows_reordered > 0) {
      std::cerr << "semmap flow: warning: " << args.tracks_path << ": " << tracked.rows_reordered
                << " rows go back in time within their robot; sorted by stamp\n";
    }
  } else {
    people = format == "thor" ? read_thor_csv(args.tracks_path) : read_eth_obsmat(args.tracks_path, args.eth_fps);
  }
  if (people.empty()) {
    std::cerr << "semmap flow: " << args.tracks_path << ": no observations"
              << (format == "detections" ? " (no track lasted the tracker's min_hits scans)" : "") << "\n";
    return 2;
  }
  std::optional<OccupancyGrid> background;
  if (!args.map_path.empty()) background = read_map_server_yaml(args.map_path);
  std::printf("%s: %zu observations (%s)\n", args.tracks_path.c_str(), people.size(),
              format == "thor" ? "THÖR CSV" : format == "eth" ? "ETH obsmat" : ("tracked from " + described).c_str());
  std::fflush(stdout);

  const flow::CliffBuild b = flow::build_cliff_map(people, args.options);
  for (const auto& note : b.notes) std::cerr << "semmap flow: note: " << note << "\n";
  if (b.map.locations.empty()) {
    std::cerr << "semmap flow: the map is empty: nothing written\n";
    return 1;
  }
  write_output_file(args.out_path, [&](const std::string& path) { flow::write_cliff_csv(path, b.map, args.header); });
  if (!args.png_path.empty()) {
    flow::CliffRenderOptions render;
    render.title = "semmap flow: " + std::filesystem::path(args.tracks_path).filename().string();
    render.background = background;
    write_output_file(args.png_path, [&](const std::string& path) { flow::write_cliff_png(path, b.map, render); });
  }
  std::size_t with_mixture = 0, two_or_more = 0;
  for (const auto& l : b.map.locations) {
    with_mixture += !l.components.empty();
    two_or_more += l.components.size() >= 2;
  }
  std::printf("%zu observations used (%zu moving), %zu locations on a %.2f m grid (radius %.2f m), %zu with a mixture "
              "(%zu with 2 or more directions), %zu components; %.2f s\n",
              b.observations_used, b.observations_moving, b.map.locations.size(), args.options.grid_m, args.options.radius_m,
              with_mixture, two_or_more, b.map.component_count(), b.time_ms / 1000.0);
  std::printf("wrote %s%s%s\n", args.out_path.c_str(), args.png_path.empty() ? "" : " and ", args.png_path.c_str());
  return 0;
}

}  // namespace

Tool add_flow(CLI::App& app) {
  auto* command = app.add_subcommand("flow", "CLiFF-map of people's motion (directions, speeds, intensity) from tracks");
  auto args = std::make_shared<FlowArgs>();
  command->add_option("tracks", args->tracks_path,
                      "tracked people (THÖR CSV t,id,x,y,speed,heading; ETH obsmat.txt) or a detector's output (CSV t,x,y "
                      "or with a header naming t, x, y and robot_id; tracked here)")
      ->required();
  command->add_option("--out", args->out_path, "CLiFF-map CSV to write (x,y,theta,rho,cov1..4,w,motion_ratio,observation_ratio)")
      ->required();
  command->add_option("--format", args->format, "auto (from the name and first line), thor, eth or detections")
      ->check(CLI::IsMember({"auto", "thor", "eth", "detections"}))
      ->capture_default_str();
  command->add_option("--eth-fps", args->eth_fps, "ETH video frame rate (stamp = frame / fps; 25 for seq_hotel)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  command->add_option("--grid", args->options.grid_m, "lattice step, m")->capture_default_str();
  command->add_option("--radius", args->options.radius_m, "a location sees the observations within this, m")->capture_default_str();
  command->add_option("--min-observations", args->options.min_observations, "fewer within the radius: no location")
      ->capture_default_str();
  command->add_option("--png", args->png_path, "arrows image: one arrow per component, width and opacity ~ weight x p");
  command->add_option("--map", args->map_path, "map_server YAML drawn under the arrows (same frame as the tracks)");
  command->add_flag("--header", args->header, "write a header line (the reference's files have none)");
  command->add_option("--gate", args->tracker.gate_m, "detections: a detection joins a track predicted within this, m")
      ->capture_default_str();
  command->add_option("--max-coast", args->tracker.max_coast_s, "detections: a track unseen this long ends, s")
      ->capture_default_str();
  return {command, [=] {
            if (const auto e = args->options.Validate()) {
              std::cerr << "semmap flow: option " << e->field << " " << e->rule << "\n";
              return 2;
            }
            if (const auto e = args->tracker.Validate()) {
              std::cerr << "semmap flow: --" << (e->field == "gate_m" ? "gate" : e->field == "max_coast_s" ? "max-coast" : e->field)
                        << ": " << e->rule << "\n";
              return 2;
            }
            return run_flow(*args);
          }};
}

}  // namespace semmap::tools
