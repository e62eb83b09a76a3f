#pragma once
// Per-call wall times of a benchmark, in milliseconds, and what the tables print from them.

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

namespace semmap::bench {

using Clock = std::chrono::steady_clock;

inline double ms_since(Clock::time_point t0) { return std::chrono::duration<double, std::milli>(Clock::now() - t0).count(); }

struct Timing {
  std::vector<double> ms;
  double total() const {
    double s = 0.0;
    for (double v : ms) s += v;
    return s;
  }
  double mean() const { return ms.empty() ? 0.0 : total() / static_cast<double>(ms.size()); }
  double percentile(double p) const {
    if (ms.empty()) return 0.0;
    std::vector<double> v = ms;
    std::sort(v.begin(), v.end());
    const auto k = static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size()))) - 1;
    return v[std::min(k, v.size() - 1)];
  }
  double max() const { return ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end()); }
  double rate() const { return total() > 0 ? 1000.0 * static_cast<double>(ms.size()) / total() : 0.0; }  // per s
};

}  // namespace semmap::bench
