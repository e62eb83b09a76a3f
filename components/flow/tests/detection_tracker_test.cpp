// The tracker on synthetic walkers seen at 10 Hz with 10 cm noise, 10 % of detections missed and
// clutter: each walker's detections get its speed and heading.
#include "semmap/flow/detection_tracker.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

namespace semmap::flow {
namespace {

struct Walker {
  Eigen::Vector2d start_m, velocity_mps;
};

double angle_deg(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * M_PI)) * 180.0 / M_PI; }

TEST(DetectionTracker, NoisyWalkersWithMissesAndClutter) {
  // Six walkers at 0.8-1.5 m/s in different directions, 3 m or more apart for the whole run.
  const std::vector<Walker> walkers = {
      {{0, 0}, {1.2, 0}},   {{0, 4}, {1.0, 0.3}},  {{20, 8}, {-1.4, 0}},
      {{10, -6}, {0, 1.1}}, {{25, 12}, {-0.8, -0.8}}, {{5, 14}, {0.9, -0.2}}};
  std::mt19937 rng(11);
  std::normal_distribution<double> noise(0.0, 0.1);
  std::uniform_real_distribution<double> unit(0.0, 1.0), area_x(-5, 30), area_y(-10, 20);
  DetectionTracker tracker;
  std::size_t emitted = 0, on_walker = 0, true_detections = 0;
  std::vector<double> heading_error, speed_error;
  for (int k = 0; k < 100; ++k) {  // 10 s
    const double t = 0.1 * k;
    std::vector<Eigen::Vector2d> detections;
    std::vector<int> owner;
    for (std::size_t w = 0; w < walkers.size(); ++w) {
      if (unit(rng) < 0.1) continue;  // missed
      detections.push_back(walkers[w].start_m + walkers[w].velocity_mps * t + Eigen::Vector2d(noise(rng), noise(rng)));
      owner.push_back(static_cast<int>(w));
      ++true_detections;
    }
    for (int c = 0; c < 2; ++c) {  // two false positives a scan, anywhere
      detections.emplace_back(area_x(rng), area_y(rng));
      owner.push_back(-1);
    }
    for (const PersonObservation& o : tracker.update(t, detections)) {
      ++emitted;
      const Eigen::Vector2d p(o.x_m, o.y_m);
      const auto d = std::find_if(detections.begin(), detections.end(), [&](const Eigen::Vector2d& q) { return q == p; });
      ASSERT_NE(d, detections.end());
      const int w = owner[static_cast<std::size_t>(d - detections.begin())];
      if (w < 0) continue;
      ++on_walker;
      const Eigen::Vector2d v = walkers[static_cast<std::size_t>(w)].velocity_mps;
      heading_error.push_back(angle_deg(o.heading_rad, std::atan2(v.y(), v.x())));
      speed_error.push_back(std::abs(o.speed_mps - v.norm()));
    }
  }
  ASSERT_FALSE(heading_error.empty());
  std::sort(heading_error.begin(), heading_error.end());
  std::sort(speed_error.begin(), speed_error.end());
  // A 1 s line through ~9 positions of 10 cm noise: slope sd ~0.1 m/s, ~5 deg at 1.2 m/s.
  // Measured: median 3.5 deg, 95th percentile 12.4 deg, speed median 0.066 m/s, 94 % of the true
  // detections given a velocity, 0.2 % of the observations from clutter.
  EXPECT_LT(heading_error[heading_error.size() / 2], 6.0);
  EXPECT_LT(heading_error[heading_error.size() * 95 / 100], 20.0);
  EXPECT_LT(speed_error[speed_error.size() / 2], 0.12);
  // Every detection after a track's first ~0.5 s gets a velocity: most of them.
  EXPECT_GT(static_cast<double>(on_walker) / static_cast<double>(true_detections), 0.8);
  // Clutter seldom lasts min_hits scans inside a 1 m gate.
  EXPECT_LT(static_cast<double>(emitted - on_walker) / static_cast<double>(emitted), 0.03);
  EXPECT_EQ(tracker.stats().scans, 100u);
}

TEST(DetectionTracker, OutOfOrderScansAndBadDetectionsAreIgnored) {
  DetectionTracker tracker;
  tracker.update(1.0, {{0, 0}});
  EXPECT_TRUE(tracker.update(1.0, {{0.1, 0}}).empty());
  EXPECT_TRUE(tracker.update(0.5, {{0.1, 0}}).empty());
  EXPECT_EQ(tracker.stats().scans_out_of_order, 2u);
  tracker.update(1.1, {{std::nan(""), 0}});
  EXPECT_EQ(tracker.stats().detections_not_finite, 1u);
  EXPECT_EQ(tracker.live_tracks(), 1u);
  tracker.update(5.0, {});  // longer than max_coast_s: the track ends
  EXPECT_EQ(tracker.live_tracks(), 0u);
  TrackerOptions bad;
  bad.gate_m = 0;
  EXPECT_THROW(DetectionTracker{bad}, std::invalid_argument);
  EXPECT_FALSE(TrackerOptions{}.Validate());
}

}  // namespace
}  // namespace semmap::flow
