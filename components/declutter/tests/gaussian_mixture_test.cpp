// The two-component mixture and its threshold, on samples of a known mixture.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "semmap/declutter/gaussian_mixture.hpp"

namespace semmap::declutter {
namespace {

double weighted_pdf(const GaussianComponent& c, double x) {
  return c.weight * std::exp(-0.5 * std::pow((x - c.mean) / c.sigma, 2)) / (c.sigma * std::sqrt(2 * M_PI));
}

// 30 % clutter N(0.2, 0.05) and 70 % structure N(0.65, 0.1), 200 000 samples: the fit recovers
// the parameters within a few standard errors (weights ~0.001, means ~0.0005 at this size; the
// bounds are 10x that) and the threshold within 0.005 of the crossing of the TRUE weighted pdfs.
TEST(GaussianMixture, RecoversAKnownMixtureAndItsCrossing) {
  const GaussianComponent low{0.3, 0.2, 0.05}, high{0.7, 0.65, 0.1};
  std::mt19937 rng(7);
  std::bernoulli_distribution pick_high(high.weight);
  std::normal_distribution<double> n_low(low.mean, low.sigma), n_high(high.mean, high.sigma);
  std::vector<float> values(200000);
  for (float& v : values) v = static_cast<float>(pick_high(rng) ? n_high(rng) : n_low(rng));
  const auto m = fit_gaussian_mixture2(values);
  ASSERT_TRUE(m.has_value());
  EXPECT_TRUE(m->converged);
  EXPECT_NEAR(m->low.weight, low.weight, 0.01);
  EXPECT_NEAR(m->low.mean, low.mean, 0.005);
  EXPECT_NEAR(m->low.sigma, low.sigma, 0.005);
  EXPECT_NEAR(m->high.mean, high.mean, 0.005);
  EXPECT_NEAR(m->high.sigma, high.sigma, 0.005);

  // True crossing between the means, by bisection on the true parameters.
  double a = low.mean, b = high.mean;
  for (int i = 0; i < 100; ++i) {
    const double mid = 0.5 * (a + b);
    (weighted_pdf(high, mid) < weighted_pdf(low, mid) ? a : b) = mid;
  }
  const MixtureThreshold t = mixture_threshold(*m, -0.2, 1.1);
  EXPECT_TRUE(t.between_means);
  EXPECT_NEAR(t.value, a, 0.005);
  EXPECT_GT(t.value, low.mean);
  EXPECT_LT(t.value, high.mean);
}

TEST(GaussianMixture, NeedsTwoDistinctValues) {
  EXPECT_FALSE(fit_gaussian_mixture2({}).has_value());
  EXPECT_FALSE(fit_gaussian_mixture2({0.5f, 0.5f, 0.5f}).has_value());
  EXPECT_FALSE(fit_gaussian_mixture2({NAN, 0.5f}).has_value());
  EXPECT_TRUE(fit_gaussian_mixture2({0.1f, 0.1f, 0.9f, 0.9f}).has_value());
}

// When the low component is so light that the high one outweighs it even at its own mean, there
// is no crossing between the means; the original's rule (first step where high wins) applies.
TEST(GaussianMixture, WithoutACrossingBetweenTheMeansTheOriginalRuleApplies) {
  GaussianMixture2 m;
  m.low = {0.01, 0.4, 0.2};
  m.high = {0.99, 0.5, 0.2};
  const MixtureThreshold t = mixture_threshold(m, 0.0, 1.0);
  EXPECT_FALSE(t.between_means);
  EXPECT_GE(t.value, 0.0);
  EXPECT_LT(t.value, 0.4);
  EXPECT_GT(weighted_pdf(m.high, t.value), weighted_pdf(m.low, t.value));
}

}  // namespace
}  // namespace semmap::declutter
