#pragma once
// A two-component 1D Gaussian mixture fitted by EM, and the threshold where its weighted
// densities cross: ROSE's automatic split of scores into clutter (low) and structure (high).

#include <optional>
#include <vector>

namespace semmap::declutter {

struct GaussianComponent {
  double weight = 0;
  double mean = 0;
  double sigma = 0;
};

struct GaussianMixture2 {
  GaussianComponent low;   // the component with the lower mean
  GaussianComponent high;
  int iterations = 0;
  bool converged = false;
};

// EM over `values` (at least 2 distinct finite values, else nullopt). For speed the values are
// binned into `bins` equal bins over [min, max], each bin represented by the mean of its values
// (a bin of width (max - min) / 1024 moves a mean by far less than the spread of a component).
// Initialised by 1D k-means from min and max; stops when the mean log-likelihood changes by less
// than 1e-7 or after 500 iterations. Variances are floored at 1e-6 * (max - min)^2.
std::optional<GaussianMixture2> fit_gaussian_mixture2(const std::vector<float>& values, int bins = 1024);

struct MixtureThreshold {
  double value = 0;
  // true: the densities cross between the two means; false: they do not, and value is the
  // original's rule instead (the first of 1000 steps over [min, max] where high outweighs low).
  bool between_means = false;
};

// The point s in [low.mean, high.mean] where low.weight * N_low(s) = high.weight * N_high(s).
MixtureThreshold mixture_threshold(const GaussianMixture2& mixture, double min_value, double max_value);

}  // namespace semmap::declutter
