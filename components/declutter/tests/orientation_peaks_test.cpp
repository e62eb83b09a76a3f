// Peaks of a circular profile by prominence, and their pairing pi apart.
#include <gtest/gtest.h>

#include <cmath>

#include "semmap/declutter/orientation_peaks.hpp"

namespace semmap::declutter {
namespace {

std::vector<double> bumps(int n, const std::vector<std::pair<double, double>>& centre_rad_height) {
  std::vector<double> p(static_cast<std::size_t>(n), 1.0);
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n;
    for (const auto& [c, h] : centre_rad_height) {
      double d = std::fmod(std::abs(a - c), 2 * M_PI);
      d = std::min(d, 2 * M_PI - d);
      p[static_cast<std::size_t>(i)] += h * std::exp(-0.5 * std::pow(d / 0.02, 2));
    }
  }
  return p;
}

TEST(OrientationPeaks, FindsPeaksAcrossTheWrapAndRefinesThem) {
  // Peaks at 0 (on the wrap), pi, 0.7 and 0.7 + pi; a small one at 2.0 below the prominence bound.
  const auto p = bumps(720, {{0.0, 10}, {M_PI, 10}, {0.7003, 5}, {0.7003 + M_PI, 5}, {2.0, 0.3}});
  const auto peaks = find_circular_peaks(p, 1.0);
  ASSERT_EQ(peaks.size(), 4u);
  int near_zero = 0;
  for (const auto& pk : peaks) {
    near_zero += std::min(pk.angle_rad, 2 * M_PI - pk.angle_rad) < 1e-3;
    EXPECT_GT(pk.prominence, 4.9);
  }
  EXPECT_EQ(near_zero, 1);
  const auto axes = pair_opposite_peaks(peaks, 0.1);
  ASSERT_EQ(axes.size(), 2u);
  EXPECT_LT(std::min(axes[0], M_PI - axes[0]), 1e-3);  // strongest first
  EXPECT_NEAR(axes[1], 0.7003, 2e-3);                  // refined below the 0.0087 rad bin
}

TEST(OrientationPeaks, APeakWithoutItsOppositeMakesNoPair) {
  const auto p = bumps(360, {{1.0, 10}, {1.0 + M_PI + 0.3, 10}});
  const auto peaks = find_circular_peaks(p, 1.0);
  ASSERT_EQ(peaks.size(), 2u);
  EXPECT_TRUE(pair_opposite_peaks(peaks, 0.1).empty());
  EXPECT_EQ(pair_opposite_peaks(peaks, 0.35).size(), 1u);
}

TEST(OrientationPeaks, FlatProfileHasNoPeaksAndPlateausCountOnce) {
  EXPECT_TRUE(find_circular_peaks(std::vector<double>(100, 3.0), 0.0).empty());
  std::vector<double> plateau(100, 0.0);
  for (int i = 40; i < 45; ++i) plateau[static_cast<std::size_t>(i)] = 2.0;
  const auto peaks = find_circular_peaks(plateau, 0.5);
  ASSERT_EQ(peaks.size(), 1u);
  EXPECT_EQ(peaks[0].bin, 42);
  EXPECT_DOUBLE_EQ(peaks[0].prominence, 2.0);
}

TEST(OrientationPeaks, SmoothingKeepsTheSumAndWraps) {
  std::vector<double> p(50, 0.0);
  p[0] = 1.0;
  const auto s = smooth_circular(p, 0.5);
  double sum = 0;
  for (double v : s) sum += v;
  EXPECT_NEAR(sum, 1.0, 1e-12);
  EXPECT_GT(s[49], 0.0);  // mass spread across the wrap
  EXPECT_DOUBLE_EQ(s[1], s[49]);
}

}  // namespace
}  // namespace semmap::declutter
