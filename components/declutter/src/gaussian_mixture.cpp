#include "semmap/declutter/gaussian_mixture.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace semmap::declutter {
namespace {

struct WeightedValue {
  double value = 0;
  double count = 0;
};

double log_weighted_density(const GaussianComponent& c, double x) {
  const double z = (x - c.mean) / c.sigma;
  return std::log(c.weight) - std::log(c.sigma) - 0.5 * std::log(2 * M_PI) - 0.5 * z * z;
}

}  // namespace

std::optional<GaussianMixture2> fit_gaussian_mixture2(const std::vector<float>& values, int bins) {
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    lo = std::min(lo, double{v});
    hi = std::max(hi, double{v});
  }
  if (!(hi > lo) || bins < 2) return std::nullopt;

  // Bin: each bin holds the count and the mean of its values.
  std::vector<WeightedValue> binned(static_cast<std::size_t>(bins));
  const double scale = bins / (hi - lo);
  for (float v : values) {
    if (!std::isfinite(v)) continue;
    const int b = std::min(bins - 1, static_cast<int>((v - lo) * scale));
    binned[static_cast<std::size_t>(b)].value += v;
    binned[static_cast<std::size_t>(b)].count += 1;
  }
  std::vector<WeightedValue> points;
  double total = 0;
  for (const auto& b : binned) {
    if (b.count == 0) continue;
    points.push_back({b.value / b.count, b.count});
    total += b.count;
  }

  // 1D k-means from the extremes gives the initial split.
  double c_low = lo, c_high = hi;
  for (int it = 0; it < 50; ++it) {
    double s_low = 0, n_low = 0, s_high = 0, n_high = 0;
    for (const auto& p : points) {
      if (std::abs(p.value - c_low) <= std::abs(p.value - c_high)) {
        s_low += p.value * p.count;
        n_low += p.count;
      } else {
        s_high += p.value * p.count;
        n_high += p.count;
      }
    }
    const double new_low = n_low > 0 ? s_low / n_low : c_low, new_high = n_high > 0 ? s_high / n_high : c_high;
    if (new_low == c_low && new_high == c_high) break;
    c_low = new_low;
    c_high = new_high;
  }
  const double var_floor = 1e-6 * (hi - lo) * (hi - lo);
  GaussianMixture2 m;
  {
    double n_low = 0, v_low = 0, n_high = 0, v_high = 0;
    for (const auto& p : points) {
      if (std::abs(p.value - c_low) <= std::abs(p.value - c_high)) {
        n_low += p.count;
        v_low += p.count * (p.value - c_low) * (p.value - c_low);
      } else {
        n_high += p.count;
        v_high += p.count * (p.value - c_high) * (p.value - c_high);
      }
    }
    if (n_low == 0 || n_high == 0) return std::nullopt;
    m.low = {n_low / total, c_low, std::sqrt(std::max(var_floor, v_low / n_low))};
    m.high = {n_high / total, c_high, std::sqrt(std::max(var_floor, v_high / n_high))};
  }

  double previous_ll = -std::numeric_limits<double>::infinity();
  std::vector<double> r_low(points.size());
  for (m.iterations = 1; m.iterations <= 500; ++m.iterations) {
    // E step: responsibilities, computed in log space so that far tails do not underflow.
    double ll = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double a = log_weighted_density(m.low, points[i].value), b = log_weighted_density(m.high, points[i].value);
      const double mx = std::max(a, b);
      const double log_sum = mx + std::log(std::exp(a - mx) + std::exp(b - mx));
      r_low[i] = std::exp(a - log_sum);
      ll += points[i].count * log_sum;
    }
    ll /= total;
    // M step.
    double n_low = 0, s_low = 0, n_high = 0, s_high = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      n_low += points[i].count * r_low[i];
      s_low += points[i].count * r_low[i] * points[i].value;
      n_high += points[i].count * (1 - r_low[i]);
      s_high += points[i].count * (1 - r_low[i]) * points[i].value;
    }
    if (n_low <= 0 || n_high <= 0) return std::nullopt;  // a component died: no two-way split
    const double mean_low = s_low / n_low, mean_high = s_high / n_high;
    double q_low = 0, q_high = 0;
    for (std::size_t i = 0; i < points.size(); ++i) {
      const double dl = points[i].value - mean_low, dh = points[i].value - mean_high;
      q_low += points[i].count * r_low[i] * dl * dl;
      q_high += points[i].count * (1 - r_low[i]) * dh * dh;
    }
    m.low = {n_low / total, mean_low, std::sqrt(std::max(var_floor, q_low / n_low))};
    m.high = {n_high / total, mean_high, std::sqrt(std::max(var_floor, q_high / n_high))};
    if (std::abs(ll - previous_ll) < 1e-7) {
      m.converged = true;
      break;
    }
    previous_ll = ll;
  }
  m.iterations = std::min(m.iterations, 500);
  if (m.low.mean > m.high.mean) std::swap(m.low, m.high);
  return m;
}

MixtureThreshold mixture_threshold(const GaussianMixture2& m, double min_value, double max_value) {
  // g > 0 where the high component outweighs the low one.
  const auto g = [&](double x) { return log_weighted_density(m.high, x) - log_weighted_density(m.low, x); };
  double a = m.low.mean, b = m.high.mean;
  if (g(a) < 0 && g(b) > 0) {
    for (int i = 0; i < 100; ++i) {
      const double mid = 0.5 * (a + b);
      (g(mid) < 0 ? a : b) = mid;
    }
    return {0.5 * (a + b), true};
  }
  // The original's rule (tkucner/rose, __get_gmm_threshold).
  const double step = (max_value - min_value) / 1000;
  for (int i = 0; i < 1000; ++i) {
    const double x = min_value + i * step;
    if (g(x) > 0) return {x, false};
  }
  return {min_value, false};
}

}  // namespace semmap::declutter
