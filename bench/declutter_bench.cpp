// ROSE decluttering on real maps, on one core: dominant directions, the automatic threshold, the
// share of occupied cells removed, and the time of each step, with FFTW beside OpenCV's DFT.
//
// Maps (map_server YAML): by default ../shared/data/maps/arla_warehouse/arla_state.yaml read with
// occupied_thresh 0.65 instead of its 0.35 (which makes its grey background occupied, see
// docs/formats.md; at 0.65 only the white walls and pillars are) and
// ../shared/data/maps/willow_garage/willow-2010-02-18-0.10.yaml read with occupied_thresh 0.2
// instead of 0.65 (its walls are drawn in greys 13..204; at 0.65 only 544 cells are occupied);
// or give paths (read as written, or with --occupied-thresh). The process is
// pinned to one CPU and OpenCV to one thread. Timed: semmap::declutter::declutter with default
// options (Orkla's), best of --repeat runs, map loading not included.
//
// Peer, on the dominant step (the forward DFT of the padded binary map): FFTW 3 single precision,
// r2c 2D of the same size, FFTW_ESTIMATE (plan creation not timed) - what numpy's / scipy's FFT in
// the original Python does in kind (numpy uses pocketfft, a port of FFTPACK, slower than FFTW).
//
// --images DIR writes DIR/<stem>_removed.png (input map, removed cells yellow) and
// DIR/<stem>_score.png for each map.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <CLI/CLI.hpp>
#include <fftw3.h>
#include <opencv2/core.hpp>

#include "pin_cpu.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/declutter/declutter.hpp"
#include "semmap/declutter/declutter_outputs.hpp"

namespace {

using Clock = std::chrono::steady_clock;

double fftw_forward_ms(int n, int rows_with_data, int repeat) {
  float* in = fftwf_alloc_real(static_cast<std::size_t>(n) * static_cast<std::size_t>(n));
  fftwf_complex* out = fftwf_alloc_complex(static_cast<std::size_t>(n) * static_cast<std::size_t>(n / 2 + 1));
  fftwf_plan plan = fftwf_plan_dft_r2c_2d(n, n, in, out, FFTW_ESTIMATE);
  double best = 1e30;
  for (int k = 0; k < repeat; ++k) {
    for (int i = 0; i < n * n; ++i) in[i] = (i / n < rows_with_data && (i * 7919) % 13 == 0) ? 1.0f : 0.0f;
    const auto t = Clock::now();
    fftwf_execute(plan);
    best = std::min(best, std::chrono::duration<double, std::milli>(Clock::now() - t).count());
  }
  fftwf_destroy_plan(plan);
  fftwf_free(in);
  fftwf_free(out);
  return best;
}

std::string read_text(const std::string& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"ROSE decluttering on real maps (docs/performance.md)"};
  std::vector<std::string> maps;
  int repeat = 5;
  std::string images_dir;
  double occupied_thresh = -1;
  app.add_option("maps", maps, "map_server YAML files (default: Arla and Willow Garage from ../shared/data)");
  app.add_option("--repeat", repeat, "best of this many runs")->capture_default_str();
  app.add_option("--images", images_dir, "write <stem>_removed.png and <stem>_score.png here");
  app.add_option("--occupied-thresh", occupied_thresh, "override the YAML's occupied_thresh for the given maps");
  CLI11_PARSE(app, argc, argv);
  std::vector<double> thresholds(maps.size(), occupied_thresh);
  if (maps.empty()) {
    const std::string data = std::string(SEMMAP_SOURCE_DIR) + "/../shared/data/maps";
    maps = {data + "/arla_warehouse/arla_state.yaml", data + "/willow_garage/willow-2010-02-18-0.10.yaml"};
    thresholds = {0.65, 0.2};
  }
  const auto cpu = semmap::bench::pin_to_current_cpu();
  cv::setNumThreads(1);
  std::printf("pinned to CPU %s; OpenCV threads %d; best of %d runs\n", cpu ? std::to_string(*cpu).c_str() : "(not pinned)",
              cv::getNumThreads(), repeat);
  for (std::size_t m = 0; m < maps.size(); ++m) {
    const std::string& path = maps[m];
    if (!std::filesystem::exists(path)) {
      std::printf("%s: absent, skipped\n", path.c_str());
      continue;
    }
    semmap::OccupancyGrid grid;
    if (thresholds[m] >= 0) {
      semmap::MapMetadata metadata = semmap::parse_map_metadata(read_text(path), path);
      metadata.occupied_thresh = thresholds[m];
      grid = semmap::to_occupancy_grid(semmap::read_map_image(metadata.image_path), metadata);
    } else {
      grid = semmap::read_map_server_yaml(path);
    }
    const semmap::declutter::RoseOptions options;
    semmap::declutter::DeclutterResult best;
    best.timings.total_ms = 1e30;
    for (int k = 0; k < repeat; ++k) {
      semmap::declutter::DeclutterResult r = semmap::declutter::declutter(grid, options);
      if (r.timings.total_ms < best.timings.total_ms) best = std::move(r);
    }
    const auto& t = best.timings;
    std::printf("%s (occupied_thresh %s): %d x %d cells @ %.3f m, DFT %d x %d, %zu occupied\n", path.c_str(),
                thresholds[m] >= 0 ? std::to_string(thresholds[m]).c_str() : "as written", grid.width, grid.height,
                grid.resolution_m, best.dft_size, best.dft_size, best.occupied_cells);
    std::printf("  status %s; directions (deg):", semmap::declutter::to_string(best.status));
    for (double d : best.directions_rad) std::printf(" %.2f", d * 180.0 / M_PI);
    std::printf("\n  threshold %.3f (%s%s); removed %zu cells = %.1f %% of occupied\n", best.threshold,
                best.threshold_automatic ? "automatic" : "fixed",
                best.threshold_automatic ? (best.threshold_between_means ? ", between the means" : ", original's fallback rule") : "",
                best.removed_cells, 100.0 * double(best.removed_cells) / double(std::max<std::size_t>(1, best.occupied_cells)));
    if (best.mixture) {
      std::printf("  mixture: low w %.3f mean %.3f sd %.3f | high w %.3f mean %.3f sd %.3f (%d iterations)\n",
                  best.mixture->low.weight, best.mixture->low.mean, best.mixture->low.sigma, best.mixture->high.weight,
                  best.mixture->high.mean, best.mixture->high.sigma, best.mixture->iterations);
    }
    std::printf("  time %.1f ms: binarise %.1f, DFT %.1f, unfold %.1f, peaks %.2f, mask+inverse+score %.1f, GMM %.2f\n",
                t.total_ms, t.binarise_ms, t.dft_ms, t.unfold_ms, t.peaks_ms, t.inverse_ms, t.gmm_ms);
    std::printf("  peer: FFTW r2c forward DFT of the same size %.1f ms (semmap's OpenCV forward DFT %.1f ms)\n",
                fftw_forward_ms(best.dft_size, grid.height, repeat), t.dft_ms);
    if (!images_dir.empty()) {
      const std::string stem = std::filesystem::path(path).stem().string();
      const std::string tmp = images_dir + "/" + stem + "_outputs";
      semmap::declutter::write_declutter_outputs(tmp, grid, best, options);
      std::filesystem::copy_file(tmp + "/removed.png", images_dir + "/" + stem + "_removed.png",
                                 std::filesystem::copy_options::overwrite_existing);
      std::filesystem::copy_file(tmp + "/score.png", images_dir + "/" + stem + "_score.png",
                                 std::filesystem::copy_options::overwrite_existing);
      std::filesystem::remove_all(tmp);
    }
  }
  return 0;
}
