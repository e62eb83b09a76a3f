#pragma once
// Synthetic people for the flow tests: walkers in rectangles with a heading and speed drawn from
// normals, and where the real data (../shared/data) is.
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "semmap/core/people_tracks.hpp"

namespace semmap::flow::testing {

struct Stream {
  double min_x, max_x, min_y, max_y;  // where the walkers are, m
  double heading_rad, speed_mps;
  std::size_t count;
  double heading_sd_rad = 0.08;       // ~5 deg: people do not walk on rails
  double speed_sd_mps = 0.1;
};

inline void add_stream(std::vector<PersonObservation>& out, const Stream& s, std::mt19937& rng, std::int64_t first_id = 0) {
  std::uniform_real_distribution<double> ux(s.min_x, s.max_x), uy(s.min_y, s.max_y);
  std::normal_distribution<double> heading(s.heading_rad, s.heading_sd_rad), speed(s.speed_mps, s.speed_sd_mps);
  for (std::size_t i = 0; i < s.count; ++i) {
    PersonObservation o;
    o.stamp_s = 0.1 * static_cast<double>(i);
    o.person_id = first_id + static_cast<std::int64_t>(i / 20);  // 20 steps per person
    o.x_m = ux(rng);
    o.y_m = uy(rng);
    o.speed_mps = std::max(0.05, speed(rng));
    o.heading_rad = std::remainder(heading(rng), 2.0 * M_PI);  // as trackers give it: (-pi, pi]
    out.push_back(o);
  }
}

// Absolute difference of two angles, in [0, pi].
inline double angle_between(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)); }

inline double deg(double rad) { return rad * 180.0 / M_PI; }

inline std::string shared_data_dir() {
  const std::string dir = std::string(SEMMAP_SOURCE_DIR) + "/../shared/data";
  std::FILE* f = std::fopen((dir + "/pedestrians/thor1/tracks.csv").c_str(), "r");
  if (f == nullptr) return "";
  std::fclose(f);
  return dir;
}

}  // namespace semmap::flow::testing
