#include "semmap/shelves/pole_directions.hpp"

#include <cmath>

namespace semmap::shelves {

double wrap_half_pi(double yaw) {
  while (yaw > M_PI / 2) yaw -= M_PI;
  while (yaw <= -M_PI / 2) yaw += M_PI;
  return yaw;
}

double dominant_pole_direction(const std::vector<Pole>& poles, double max_pair_m) {
  std::vector<double> histogram(180, 0.0);
  for (std::size_t i = 0; i < poles.size(); ++i) {
    for (std::size_t j = i + 1; j < poles.size(); ++j) {
      const Eigen::Vector2d d = poles[j].xy_m - poles[i].xy_m;
      if (d.norm() > max_pair_m || d.norm() < 0.3) continue;
      double a = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
      if (a < 0) a += 180.0;
      histogram[static_cast<std::size_t>(a) % 180] += 1.0;
    }
  }
  std::size_t peak = 0;
  double best = -1;
  for (std::size_t b = 0; b < 180; ++b) {
    const double smoothed = histogram[(b + 179) % 180] + 2 * histogram[b] + histogram[(b + 1) % 180];
    if (smoothed > best) {
      best = smoothed;
      peak = b;
    }
  }
  // Refined below the bin: the mean direction of the pairs within a bin and a half of the peak
  // (half a degree is 0.4 m at the end of a 50 m rack).
  // A few rounds, each window centred on the last mean.
  double direction = (static_cast<double>(peak) + 0.5) * M_PI / 180.0;
  for (int round = 0; round < 4; ++round) {
    double sum = 0, n = 0;
    for (std::size_t i = 0; i < poles.size(); ++i) {
      for (std::size_t j = i + 1; j < poles.size(); ++j) {
        const Eigen::Vector2d d = poles[j].xy_m - poles[i].xy_m;
        if (d.norm() > max_pair_m || d.norm() < 0.3) continue;
        const double offset = wrap_half_pi(std::atan2(d.y(), d.x()) - direction);
        if (std::abs(offset) <= 1.5 * M_PI / 180.0) {
          sum += offset;
          n += 1;
        }
      }
    }
    if (n > 0) direction += sum / n;
  }
  return wrap_half_pi(direction);
}


}  // namespace semmap::shelves
