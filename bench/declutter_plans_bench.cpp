// ROSE on real floor plans drawn empty and furnished (../shared/data/maps/furnished_plans):
// semmap's declutter beside the original Python ROSE (github.com/tkucner/rose, run by
// bench/peers/rose_original.py) on the same binarised input, both scored the same way.
//
// Input: NAME_furnitures.png binarised at grey < --occupied-below (0.35): a laser sees the walls
// and the furniture's outlines, which the plans draw dark; the light fills (0.83), the unknown
// outside (0.698) and the drawings' mid greys are not occupied. The empty plan NAME.png,
// binarised the same way, is the structure. Scores (semmap::declutter::evaluate_against_plan,
// 1 cell of slack): structure kept = the empty plan's occupied cells with an occupied output
// cell within 1 cell; clutter removed = the furnished plan's occupied cells with no empty-plan
// cell within 1 cell that the output made free. Plans with fewer than --min-clutter clutter cells
// have no clutter figure.
//
//   declutter_plans_bench [--plans DIR] [--rose-dir CHECKOUT] [--images DIR] [--only NAME]
//
// --rose-dir: a checkout of tkucner/rose (without it only semmap runs); --peer-threshold auto (its
// mixture, the default) or a value (its simple_filter_map, as its ROSE.py applies 0.18). Times: semmap's
// declutter() call; the original's CPU time from constructing its FFTStructureExtraction to its
// histogram_filtering() (image reading and writing excluded for both).

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include "semmap/declutter/declutter.hpp"
#include "semmap/declutter/declutter_evaluation.hpp"
#include "semmap/declutter/declutter_outputs.hpp"

namespace fs = std::filesystem;
using semmap::OccupancyGrid;

namespace {

// Image (row 0 on top) to a grid (row 0 lowest y), occupied where grey < occupied_below.
OccupancyGrid binarised(const cv::Mat& grey, double occupied_below) {
  OccupancyGrid grid;
  grid.width = grey.cols;
  grid.height = grey.rows;
  grid.resolution_m = 0.05;
  grid.cells.assign(static_cast<std::size_t>(grid.width) * static_cast<std::size_t>(grid.height), OccupancyGrid::kFree);
  for (int r = 0; r < grey.rows; ++r) {
    for (int c = 0; c < grey.cols; ++c) {
      if (grey.at<std::uint8_t>(r, c) < occupied_below * 255.0) grid.at(c, grid.height - 1 - r) = OccupancyGrid::kOccupied;
    }
  }
  return grid;
}

cv::Mat to_image(const OccupancyGrid& grid) {
  cv::Mat image(grid.height, grid.width, CV_8U);
  for (int r = 0; r < grid.height; ++r) {
    for (int c = 0; c < grid.width; ++c) image.at<std::uint8_t>(r, c) = grid.at(c, grid.height - 1 - r) >= 65 ? 0 : 255;
  }
  return image;
}

// The original's output read back; nullopt (with a message) when it failed.
struct PeerRun {
  OccupancyGrid decluttered;
  std::string summary;  // its JSON line
  bool ok = false;
};

PeerRun run_original(const std::string& rose_dir, const std::string& threshold, const OccupancyGrid& input, const fs::path& work) {
  PeerRun run;
  const fs::path in = work / "input.png", out = work / "output.png", log = work / "peer.txt";
  cv::imwrite(in.string(), to_image(input));
  fs::remove(out);
  const std::string command = std::string("/usr/bin/python3 ") + SEMMAP_SOURCE_DIR + "/bench/peers/rose_original.py --rose-dir '" +
                              rose_dir + "' --threshold " + threshold + " '" + in.string() + "' '" + out.string() + "' > '" + log.string() + "' 2>&1";
  const int status = std::system(command.c_str());
  std::ifstream text(log);
  std::stringstream lines;
  lines << text.rdbuf();
  run.summary = lines.str();
  while (!run.summary.empty() && run.summary.back() == '\n') run.summary.pop_back();
  if (status != 0 || !fs::exists(out)) return run;
  run.decluttered = binarised(cv::imread(out.string(), cv::IMREAD_GRAYSCALE), 0.5);
  run.ok = run.decluttered.width == input.width && run.decluttered.height == input.height;
  return run;
}

// The value after "key": in the peer's one-line JSON, as printed ("null" when it has none).
std::string json_field(const std::string& line, const std::string& key) {
  const std::size_t at = line.find("\"" + key + "\": ");
  if (at == std::string::npos) return "?";
  const std::size_t from = at + key.size() + 4;
  return line.substr(from, line.find_first_of(",}", from) - from);
}

double median(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  const std::size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

double minimum(const std::vector<double>& v) { return v.empty() ? NAN : *std::min_element(v.begin(), v.end()); }

std::string cell(double share, bool has) {
  char text[32];
  if (!has) return "-";
  std::snprintf(text, sizeof text, "%.3f", share);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ROSE on real floor plans, empty and furnished: semmap beside the original (docs/performance.md)"};
  std::string plans_dir = std::string(SEMMAP_SOURCE_DIR) + "/../shared/data/maps/furnished_plans";
  std::string rose_dir, images_dir, only, peer_threshold = "auto";
  double occupied_below = 0.35;
  std::size_t min_clutter = 200;
  bool diagnose = false;
  double fixed_threshold = -1;
  bool automatic = false;
  double band_half_width = -1;
  app.add_option("--plans", plans_dir, "folder of NAME.png + NAME_furnitures.png")->capture_default_str();
  app.add_option("--rose-dir", rose_dir, "checkout of github.com/tkucner/rose (the peer; without it only semmap runs)");
  app.add_option("--peer-threshold", peer_threshold, "the original's threshold: auto (its mixture) or a value (its simple_filter_map)")
      ->capture_default_str();
  app.add_option("--images", images_dir, "write NAME_semmap_removed.png (and NAME_original.png) here");
  app.add_option("--only", only, "one plan");
  app.add_option("--occupied-below", occupied_below, "grey (0..1) below which a plan's pixel is occupied")->capture_default_str();
  app.add_option("--min-clutter", min_clutter, "plans with fewer clutter cells get no clutter figure")->capture_default_str();
  app.add_option("--threshold", fixed_threshold, "semmap's fixed threshold (default: RoseOptions' filter_level)");
  app.add_flag("--automatic", automatic, "semmap with the Gaussian mixture's threshold (automatic_threshold)");
  app.add_option("--band", band_half_width, "band_half_width_cells");
  app.add_flag("--diagnose", diagnose, "print the score's quantiles on structure and clutter cells (stderr)");
  CLI11_PARSE(app, argc, argv);
  if (!fs::is_directory(plans_dir)) {
    std::printf("%s: absent, nothing to run (the shared furnished plans, ../shared/data/README.md)\n", plans_dir.c_str());
    return 0;
  }
  std::vector<std::string> names;
  for (const auto& entry : fs::directory_iterator(plans_dir)) {
    const std::string stem = entry.path().stem().string();
    const std::string suffix = "_furnitures";
    if (entry.path().extension() != ".png" || stem.size() <= suffix.size() ||
        stem.compare(stem.size() - suffix.size(), suffix.size(), suffix) != 0) {
      continue;
    }
    const std::string name = stem.substr(0, stem.size() - suffix.size());
    if (fs::exists(fs::path(plans_dir) / (name + ".png")) && (only.empty() || only == name)) names.push_back(name);
  }
  std::sort(names.begin(), names.end());
  const fs::path work = fs::temp_directory_path() / "declutter_plans_bench";
  fs::create_directories(work);
  if (!images_dir.empty()) fs::create_directories(images_dir);
  cv::setNumThreads(1);

  std::printf("ROSE on %zu furnished plans (%s), input binarised at grey < %.2f, 1 cell of slack\n", names.size(),
              plans_dir.c_str(), occupied_below);
  std::printf("| plan | occupied cells | clutter cells | semmap: kept / removed | threshold | directions | ms |%s\n",
              rose_dir.empty() ? "" : " original: kept / removed | threshold (raw) | directions | s |");
  std::printf("|---|---:|---:|---|---:|---:|---:|%s\n", rose_dir.empty() ? "" : "---|---:|---:|---:|");
  std::vector<double> kept, removed, peer_kept, peer_removed;
  int below_both = 0;
  for (const std::string& name : names) {
    const cv::Mat empty_image = cv::imread((fs::path(plans_dir) / (name + ".png")).string(), cv::IMREAD_GRAYSCALE);
    const cv::Mat furnished_image = cv::imread((fs::path(plans_dir) / (name + "_furnitures.png")).string(), cv::IMREAD_GRAYSCALE);
    if (empty_image.empty() || furnished_image.empty() || empty_image.size() != furnished_image.size()) {
      std::printf("| %s | unreadable or the two images differ in size: skipped |\n", name.c_str());
      continue;
    }
    const OccupancyGrid empty_plan = binarised(empty_image, occupied_below);
    const OccupancyGrid input = binarised(furnished_image, occupied_below);
    semmap::declutter::RoseOptions options;
    if (fixed_threshold >= 0) options.filter_level = fixed_threshold;
    if (automatic) options.automatic_threshold = true;
    if (band_half_width > 0) options.band_half_width_cells = band_half_width;
    const semmap::declutter::DeclutterResult result = semmap::declutter::declutter(input, options);
    const semmap::declutter::PlanEvaluation e = semmap::declutter::evaluate_against_plan(input, result.decluttered, empty_plan);
    const bool has_clutter = e.clutter_cells >= min_clutter;
    if (diagnose) {
      // The score's quantiles on structure and on clutter cells (no slack): whether any threshold separates them.
      std::vector<float> s_structure, s_clutter;
      for (int y = 0; y < input.height; ++y) {
        for (int x = 0; x < input.width; ++x) {
          const float v = result.score[input.index(x, y)];
          if (std::isnan(v)) continue;
          (empty_plan.at(x, y) >= 65 ? s_structure : s_clutter).push_back(v);
        }
      }
      std::sort(s_structure.begin(), s_structure.end());
      std::sort(s_clutter.begin(), s_clutter.end());
      const auto q = [](const std::vector<float>& v, double f) { return v.empty() ? NAN : v[static_cast<std::size_t>(f * (v.size() - 1))]; };
      std::fprintf(stderr, "%s: structure score q05 %.3f q25 %.3f q50 %.3f | clutter q50 %.3f q70 %.3f q90 %.3f\n", name.c_str(),
                   q(s_structure, 0.05), q(s_structure, 0.25), q(s_structure, 0.5), q(s_clutter, 0.5), q(s_clutter, 0.7), q(s_clutter, 0.9));
    }
    kept.push_back(e.structure_kept_share());
    if (has_clutter) removed.push_back(e.clutter_removed_share());
    std::printf("| %s | %zu | %zu | %s / %s | %.3f | %zu | %.0f |", name.c_str(), result.occupied_cells, e.clutter_cells,
                cell(e.structure_kept_share(), true).c_str(), cell(e.clutter_removed_share(), has_clutter).c_str(),
                result.threshold, result.directions_rad.size(), result.timings.total_ms);
    if (!images_dir.empty()) {
      const fs::path tmp = work / (name + "_outputs");
      semmap::declutter::write_declutter_outputs(tmp.string(), input, result, options);
      fs::copy_file(tmp / "removed.png", fs::path(images_dir) / (name + "_semmap_removed.png"), fs::copy_options::overwrite_existing);
      fs::remove_all(tmp);
    }
    if (!rose_dir.empty()) {
      const PeerRun peer = run_original(rose_dir, peer_threshold, input, work);
      if (!peer.ok) {
        std::printf(" failed: %s |\n", peer.summary.c_str());
        continue;
      }
      const semmap::declutter::PlanEvaluation p = semmap::declutter::evaluate_against_plan(input, peer.decluttered, empty_plan);
      peer_kept.push_back(p.structure_kept_share());
      if (has_clutter) peer_removed.push_back(p.clutter_removed_share());
      if (e.structure_kept_share() < p.structure_kept_share() && has_clutter &&
          e.clutter_removed_share() < p.clutter_removed_share()) {
        ++below_both;
      }
      const std::string threshold_used = json_field(peer.summary, "threshold");
      std::printf(" %s / %s | %.6s | %s | %.1f |", cell(p.structure_kept_share(), true).c_str(),
                  cell(p.clutter_removed_share(), has_clutter).c_str(), threshold_used.c_str(),
                  json_field(peer.summary, "directions").c_str(), std::atof(json_field(peer.summary, "cpu_s").c_str()));
      if (!images_dir.empty()) fs::copy_file(work / "output.png", fs::path(images_dir) / (name + "_original.png"), fs::copy_options::overwrite_existing);
    }
    std::printf("\n");
    std::fflush(stdout);
  }
  std::printf("semmap: structure kept median %.3f, worst %.3f; clutter removed median %.3f, worst %.3f (%zu plans with clutter)\n",
              median(kept), minimum(kept), median(removed), minimum(removed), removed.size());
  if (!rose_dir.empty()) {
    std::printf("original: structure kept median %.3f, worst %.3f; clutter removed median %.3f, worst %.3f\n", median(peer_kept),
                minimum(peer_kept), median(peer_removed), minimum(peer_removed));
    std::printf("plans where semmap is below the original on both measures: %d\n", below_both);
  }
  return 0;
}
