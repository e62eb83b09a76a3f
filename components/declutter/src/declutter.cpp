#include "semmap/declutter/declutter.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "semmap/declutter/orientation_peaks.hpp"

namespace semmap::declutter {
namespace {

using Clock = std::chrono::steady_clock;

double ms_since(Clock::time_point& t) {
  const auto now = Clock::now();
  const double ms = std::chrono::duration<double, std::milli>(now - t).count();
  t = now;
  return ms;
}

// Signed frequency of DFT index j of an n-point transform: j for the first n - n/2 indices,
// j - n for the rest (numpy's fftfreq * n).
int signed_frequency(int j, int n) { return j < n - n / 2 ? j : j - n; }

// Cumulative amplitude per orientation: the magnitude spectrum, centred, sampled on rays from the
// centre (radius 2 .. n/2 - 1 in steps of one frequency cell, bilinear), summed per ray. Radius 2
// is the first at which no bilinear sample touches the DC term, whose weight in the interpolation
// would otherwise favour the diagonals.
std::vector<double> orientation_profile(const cv::Mat& spectrum, int bins) {
  const int n = spectrum.rows, c = n / 2;
  cv::Mat centred(n, n, CV_32F);
  for (int v = 0; v < n; ++v) {
    const cv::Vec2f* row = spectrum.ptr<cv::Vec2f>(v);
    float* out = centred.ptr<float>((v + c) % n);
    for (int u = 0; u < n; ++u) out[(u + c) % n] = std::hypot(row[u][0], row[u][1]);
  }
  const int radii = std::max(1, n / 2 - 2);
  cv::Mat map_x(bins, radii, CV_32F), map_y(bins, radii, CV_32F);
  for (int b = 0; b < bins; ++b) {
    const double angle = 2 * M_PI * b / bins, ca = std::cos(angle), sa = std::sin(angle);
    float* mx = map_x.ptr<float>(b);
    float* my = map_y.ptr<float>(b);
    for (int r = 0; r < radii; ++r) {
      mx[r] = static_cast<float>(c + (r + 2) * ca);  // column: kx
      my[r] = static_cast<float>(c + (r + 2) * sa);  // row: ky
    }
  }
  cv::Mat polar;
  cv::remap(centred, polar, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_CONSTANT, cv::Scalar(0));
  std::vector<double> profile(static_cast<std::size_t>(bins));
  for (int b = 0; b < bins; ++b) {
    const float* row = polar.ptr<float>(b);
    double sum = 0;
    for (int r = 0; r < radii; ++r) sum += row[r];
    profile[static_cast<std::size_t>(b)] = sum;
  }
  return profile;
}

double wrap_pi(double a) {
  a = std::fmod(a, M_PI);
  if (a < 0) a += M_PI;
  // -1e-16 lands just below pi: a direction along x is 0, not 180 deg (printed rounded).
  return a >= M_PI - 1e-9 ? 0.0 : a;
}

}  // namespace

const char* to_string(DeclutterStatus status) {
  switch (status) {
    case DeclutterStatus::kOk: return "ok";
    case DeclutterStatus::kNoOccupiedCells: return "no occupied cells";
    case DeclutterStatus::kNoDominantDirections: return "no dominant directions";
  }
  return "?";
}

DeclutterResult declutter(const OccupancyGrid& grid, const RoseOptions& options, const ResourceLimits& limits) {
  if (const auto e = options.Validate()) throw std::invalid_argument("declutter: " + e->field + " " + e->rule);
  if (const auto e = grid.Validate()) throw std::invalid_argument("declutter: grid " + e->field + " " + e->rule);
  // The DFT's square grows with the longer side, not the cell count: checked before allocating.
  const auto side = static_cast<std::uint64_t>(std::max(grid.width, grid.height));
  if (side * side > limits.max_grid_cells) {
    throw std::invalid_argument("declutter: the grid is " + std::to_string(grid.width) + " x " +
                                std::to_string(grid.height) + " cells; its DFT works on a square of " +
                                std::to_string(side) + " x " + std::to_string(side) + " = " +
                                std::to_string(side * side) + " cells, more than the limit max_grid_cells = " +
                                std::to_string(limits.max_grid_cells));
  }
  const auto t_start = Clock::now();
  auto t = t_start;
  DeclutterResult result;
  result.decluttered = grid;
  result.score.assign(grid.cells.size(), std::numeric_limits<float>::quiet_NaN());
  result.removed.assign(grid.cells.size(), 0);
  result.threshold = std::numeric_limits<double>::quiet_NaN();
  result.threshold_automatic = options.automatic_threshold;

  // Binary map in grid order (row = grid y, lowest y first), zero-padded to a square of a size
  // the DFT is fast for. Grid order keeps spectrum angles in the grid frame (kx along x).
  for (std::int8_t cell : grid.cells) result.occupied_cells += cell >= options.occupied_min_percent;
  if (result.occupied_cells == 0) {
    result.status = DeclutterStatus::kNoOccupiedCells;
    result.timings.total_ms = ms_since(t);
    return result;
  }
  const int n = cv::getOptimalDFTSize(std::max(grid.width, grid.height));
  result.dft_size = n;
  cv::Mat binary = cv::Mat::zeros(n, n, CV_32F);
  for (int y = 0; y < grid.height; ++y) {
    float* row = binary.ptr<float>(y);
    for (int x = 0; x < grid.width; ++x) row[x] = grid.at(x, y) >= options.occupied_min_percent ? 1.0f : 0.0f;
  }
  result.timings.binarise_ms = ms_since(t);

  cv::Mat spectrum;
  cv::dft(binary, spectrum, cv::DFT_COMPLEX_OUTPUT, grid.height);  // rows past the grid are zero
  result.timings.dft_ms = ms_since(t);

  std::vector<double> profile = orientation_profile(spectrum, options.orientation_bins);
  result.timings.unfold_ms = ms_since(t);

  if (options.smooth) profile = smooth_circular(profile, options.smoothing_sigma_bins);
  const auto [lo, hi] = std::minmax_element(profile.begin(), profile.end());
  const double min_prominence = options.peak_height * (*hi - *lo);
  // A profile flat to single-precision rounding (e.g. a lone cell, whose spectrum is flat) has
  // no peaks, whatever its rounding noise looks like relative to its own range.
  const bool flat = *hi - *lo <= 1e-5 * std::abs(*hi);
  const std::vector<OrientationPeak> peaks = flat ? std::vector<OrientationPeak>{} : find_circular_peaks(profile, min_prominence);
  // Spectrum axes in the grid frame; the structure is perpendicular to them.
  const std::vector<double> spectral_axes_rad = pair_opposite_peaks(peaks, options.pair_angle_tolerance_rad);
  for (double axis : spectral_axes_rad) result.directions_rad.push_back(wrap_pi(axis + M_PI / 2 + grid.origin_yaw_rad));
  result.orientation_profile = std::move(profile);
  result.timings.peaks_ms = ms_since(t);
  if (spectral_axes_rad.empty()) {
    result.status = DeclutterStatus::kNoDominantDirections;
    result.timings.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_start).count();
    return result;
  }

  // Keep the spectrum in a band of half-width w around each axis (through the centre, so both
  // opposite peaks and the DC term), zero elsewhere; the inverse is the nominal reference map.
  std::vector<std::pair<double, double>> normals;  // (-sin, cos) of each axis
  for (double axis : spectral_axes_rad) normals.emplace_back(-std::sin(axis), std::cos(axis));
  const double w = options.band_half_width_cells;
  for (int v = 0; v < n; ++v) {
    const int ky = signed_frequency(v, n);
    cv::Vec2f* row = spectrum.ptr<cv::Vec2f>(v);
    for (int u = 0; u < n; ++u) {
      const int kx = signed_frequency(u, n);
      bool keep = false;
      for (const auto& [nx, ny] : normals) keep = keep || std::abs(nx * kx + ny * ky) <= w;
      if (!keep) row[u] = cv::Vec2f(0, 0);
    }
  }
  cv::Mat nominal;
  // The band is symmetric about the centre, so the masked spectrum stays conjugate-symmetric and
  // its inverse real (|real part| is the original's |ifft2|).
  cv::dft(spectrum, nominal, cv::DFT_INVERSE | cv::DFT_SCALE | cv::DFT_REAL_OUTPUT);
  float max_score = 0;
  for (int y = 0; y < grid.height; ++y) {
    const float* row = nominal.ptr<float>(y);
    for (int x = 0; x < grid.width; ++x) {
      if (grid.at(x, y) < options.occupied_min_percent) continue;
      const float s = std::abs(row[x]);
      result.score[grid.index(x, y)] = s;
      max_score = std::max(max_score, s);
    }
  }
  std::vector<float> occupied_scores;
  occupied_scores.reserve(result.occupied_cells);
  for (float& s : result.score) {
    if (std::isnan(s)) continue;
    s = max_score > 0 ? s / max_score : 0.0f;
    occupied_scores.push_back(s);
  }
  result.timings.inverse_ms = ms_since(t);

  result.threshold = options.filter_level;
  if (options.automatic_threshold) {
    result.mixture = fit_gaussian_mixture2(occupied_scores);
    if (result.mixture) {
      const auto [s_lo, s_hi] = std::minmax_element(occupied_scores.begin(), occupied_scores.end());
      const MixtureThreshold threshold = mixture_threshold(*result.mixture, *s_lo, *s_hi);
      result.threshold = threshold.value;
      result.threshold_between_means = threshold.between_means;
    } else {
      result.threshold = 0;  // all scores equal: no split, nothing removed
    }
    result.timings.gmm_ms = ms_since(t);
  }
  for (std::size_t i = 0; i < result.score.size(); ++i) {
    if (!(result.score[i] < result.threshold)) continue;  // NaN (not occupied) compares false
    result.removed[i] = 1;
    result.decluttered.cells[i] = OccupancyGrid::kFree;
    ++result.removed_cells;
  }
  result.timings.total_ms = std::chrono::duration<double, std::milli>(Clock::now() - t_start).count();
  return result;
}

}  // namespace semmap::declutter
