#include "semmap/declutter/orientation_peaks.hpp"

#include <algorithm>
#include <cmath>

namespace semmap::declutter {
namespace {

double wrap_two_pi(double a) {
  a = std::fmod(a, 2 * M_PI);
  return a < 0 ? a + 2 * M_PI : a;
}

// Angular distance in [0, pi].
double angular_distance(double a, double b) {
  const double d = wrap_two_pi(a - b);
  return d > M_PI ? 2 * M_PI - d : d;
}

}  // namespace

std::vector<double> smooth_circular(const std::vector<double>& profile, double sigma_bins) {
  const int n = static_cast<int>(profile.size());
  const int radius = static_cast<int>(4 * sigma_bins + 0.5);
  if (n == 0 || radius < 1) return profile;
  std::vector<double> kernel(static_cast<std::size_t>(2 * radius + 1));
  double sum = 0;
  for (int k = -radius; k <= radius; ++k) {
    kernel[static_cast<std::size_t>(k + radius)] = std::exp(-0.5 * (k / sigma_bins) * (k / sigma_bins));
    sum += kernel[static_cast<std::size_t>(k + radius)];
  }
  std::vector<double> out(profile.size(), 0.0);
  for (int i = 0; i < n; ++i) {
    double acc = 0;
    for (int k = -radius; k <= radius; ++k) {
      acc += kernel[static_cast<std::size_t>(k + radius)] * profile[static_cast<std::size_t>(((i + k) % n + n) % n)];
    }
    out[static_cast<std::size_t>(i)] = acc / sum;
  }
  return out;
}

std::vector<OrientationPeak> find_circular_peaks(const std::vector<double>& profile, double min_prominence) {
  const int n = static_cast<int>(profile.size());
  std::vector<OrientationPeak> peaks;
  if (n < 3) return peaks;
  const auto at = [&](int i) { return profile[static_cast<std::size_t>(((i % n) + n) % n)]; };
  // A flat profile has no peak; otherwise start the scan just after a strict rise so that a
  // plateau is never split across the wrap-around.
  int start = -1;
  for (int i = 0; i < n; ++i) {
    if (at(i) > at(i - 1)) {
      start = i;
      break;
    }
  }
  if (start < 0) return peaks;
  for (int s = 0; s < n; ++s) {
    const int i = start + s;
    if (!(at(i) > at(i - 1))) continue;
    int j = i;  // end of a plateau starting at i
    while (j - i < n - 1 && at(j + 1) == at(i)) ++j;
    if (!(at(j + 1) < at(i))) continue;
    const int peak = (i + j) / 2;
    const double h = at(peak);
    double left_min = h, right_min = h;
    for (int k = 1; k < n; ++k) {
      const double v = at(peak - k);
      if (v > h) break;
      left_min = std::min(left_min, v);
    }
    for (int k = 1; k < n; ++k) {
      const double v = at(peak + k);
      if (v > h) break;
      right_min = std::min(right_min, v);
    }
    const double prominence = h - std::max(left_min, right_min);
    if (prominence < min_prominence || prominence <= 0) continue;
    double offset = 0;
    if (i == j) {  // parabola through the peak and its neighbours
      const double ym = at(peak - 1), y0 = h, yp = at(peak + 1);
      const double denominator = ym - 2 * y0 + yp;
      if (denominator < 0) offset = std::clamp(0.5 * (ym - yp) / denominator, -0.5, 0.5);
    }
    const int bin = ((peak % n) + n) % n;
    peaks.push_back({bin, wrap_two_pi((bin + offset) * 2 * M_PI / n), prominence});
  }
  return peaks;
}

std::vector<double> pair_opposite_peaks(const std::vector<OrientationPeak>& peaks, double tolerance_rad) {
  std::vector<std::size_t> order(peaks.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return peaks[a].prominence > peaks[b].prominence; });
  std::vector<bool> used(peaks.size(), false);
  std::vector<double> directions;
  for (std::size_t ia : order) {
    if (used[ia]) continue;
    std::size_t best = peaks.size();
    double best_error = tolerance_rad;
    for (std::size_t ib : order) {
      if (ib == ia || used[ib]) continue;
      const double error = std::abs(M_PI - angular_distance(peaks[ia].angle_rad, peaks[ib].angle_rad));
      if (error < best_error) {
        best_error = error;
        best = ib;
      }
    }
    if (best == peaks.size()) continue;
    used[ia] = used[best] = true;
    // Mean of the two as axes (angles mod pi): average the doubled angles.
    const double a2 = 2 * peaks[ia].angle_rad, b2 = 2 * peaks[best].angle_rad;
    const double mean2 = std::atan2(std::sin(a2) + std::sin(b2), std::cos(a2) + std::cos(b2));
    directions.push_back(std::fmod(wrap_two_pi(mean2) / 2, M_PI));
  }
  return directions;
}

}  // namespace semmap::declutter
