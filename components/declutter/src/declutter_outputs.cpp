#include "semmap/declutter/declutter_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "semmap/core/map_server.hpp"

namespace semmap::declutter {
namespace {

// The grid as an image (top row = highest grid row): free white, unknown grey, occupied black.
cv::Mat map_image(const OccupancyGrid& grid, int occupied_min_percent) {
  cv::Mat image(grid.height, grid.width, CV_8UC3);
  for (int y = 0; y < grid.height; ++y) {
    cv::Vec3b* row = image.ptr<cv::Vec3b>(grid.height - 1 - y);
    for (int x = 0; x < grid.width; ++x) {
      const std::int8_t c = grid.at(x, y);
      const unsigned char v = c == OccupancyGrid::kUnknown ? 205 : (c >= occupied_min_percent ? 0 : 254);
      row[x] = cv::Vec3b(v, v, v);
    }
  }
  return image;
}

void write_image(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot write image");
}

}  // namespace

std::string rose_summary_json(const DeclutterResult& r, const RoseOptions& o) {
  using nlohmann::json;
  const auto number_or_null = [](double v) { return std::isfinite(v) ? json(v) : json(nullptr); };
  json directions_deg = json::array();
  for (double d : r.directions_rad) directions_deg.push_back(d * 180.0 / M_PI);
  json out = {
      {"status", to_string(r.status)},
      {"threshold", number_or_null(r.threshold)},
      {"threshold_automatic", r.threshold_automatic},
      {"directions_rad", r.directions_rad},
      {"directions_deg", directions_deg},
      {"occupied_cells", r.occupied_cells},
      {"removed_cells", r.removed_cells},
      {"removed_share", r.occupied_cells ? json(double(r.removed_cells) / double(r.occupied_cells)) : json(nullptr)},
      {"dft_size", r.dft_size},
      {"time_ms", r.timings.total_ms},
      {"timings_ms",
       {{"binarise", r.timings.binarise_ms}, {"dft", r.timings.dft_ms}, {"unfold", r.timings.unfold_ms},
        {"peaks", r.timings.peaks_ms}, {"inverse", r.timings.inverse_ms}, {"gmm", r.timings.gmm_ms}}},
      {"options",
       {{"occupied_min_percent", o.occupied_min_percent}, {"orientation_bins", o.orientation_bins},
        {"peak_height", o.peak_height}, {"smooth", o.smooth}, {"smoothing_sigma_bins", o.smoothing_sigma_bins},
        {"pair_angle_tolerance_rad", o.pair_angle_tolerance_rad}, {"band_half_width_cells", o.band_half_width_cells},
        {"automatic_threshold", o.automatic_threshold}, {"filter_level", o.filter_level}}},
  };
  if (r.mixture) {
    const auto component = [](const GaussianComponent& c) {
      return json{{"weight", c.weight}, {"mean", c.mean}, {"sigma", c.sigma}};
    };
    out["mixture"] = {{"low", component(r.mixture->low)}, {"high", component(r.mixture->high)},
                      {"iterations", r.mixture->iterations}, {"converged", r.mixture->converged},
                      {"threshold_between_means", r.threshold_between_means}};
  }
  return out.dump(2) + "\n";
}

void write_declutter_outputs(const std::string& dir, const OccupancyGrid& input, const DeclutterResult& r,
                             const RoseOptions& options) {
  std::filesystem::create_directories(dir);
  write_map_server(dir + "/decluttered.yaml", r.decluttered);

  // removed.png: the input with the removed cells yellow (BGR).
  cv::Mat removed = map_image(input, options.occupied_min_percent);
  cv::Mat score_png = removed.clone();
  cv::Mat score_pgm = cv::Mat::zeros(input.height, input.width, CV_8U);
  for (int y = 0; y < input.height; ++y) {
    const int image_row = input.height - 1 - y;
    for (int x = 0; x < input.width; ++x) {
      const std::size_t i = input.index(x, y);
      if (r.removed[i]) removed.at<cv::Vec3b>(image_row, x) = cv::Vec3b(0, 255, 255);
      const float s = r.score[i];
      if (std::isnan(s)) continue;
      const int level = static_cast<int>(std::lround(254.0 * std::clamp(double{s}, 0.0, 1.0)));
      score_pgm.at<unsigned char>(image_row, x) = static_cast<unsigned char>(1 + level);
    }
  }
  // Colour the occupied cells of score.png by score.
  cv::Mat coloured;
  cv::applyColorMap(score_pgm, coloured, cv::COLORMAP_VIRIDIS);
  coloured.copyTo(score_png, score_pgm > 0);

  write_image(dir + "/removed.png", removed);
  write_image(dir + "/score.png", score_png);
  write_image(dir + "/score.pgm", score_pgm);
  const std::string json_path = dir + "/rose.json";
  std::ofstream json_file(json_path);
  json_file << rose_summary_json(r, options);
  if (!json_file) throw std::runtime_error(json_path + ": cannot write");
}

}  // namespace semmap::declutter
