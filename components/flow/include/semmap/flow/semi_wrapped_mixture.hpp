#pragma once
// The per-location fit of a CLiFF-map: a semi-wrapped Gaussian mixture over (heading, speed),
// heading wrapped on the circle, speed linear. Mean-shift finds the number of components and their
// initial means, EM refines them (docs/methods/flow.md).

#include <Eigen/Core>
#include <vector>

#include "semmap/flow/cliff_map.hpp"
#include "semmap/flow/cliff_options.hpp"

namespace semmap::flow {

// One moving observation: heading (rad, any range) and speed (m/s).
using HeadingSpeed = Eigen::Vector2d;

struct MixtureFit {
  std::vector<CliffComponent> components;  // strongest first; empty when nothing fitted
  int mean_shift_modes = 0;        // clusters mean-shift found (before pruning)
  int em_iterations = 0;
  int merges = 0;                  // unimodal pairs merged (options.merge_unimodal_pairs)
  bool em_converged = false;
  double log_likelihood = 0.0;
};

// Circular-linear mean and covariance of the samples (the reference's MLE): mean heading in
// [0, 2 pi), heading variance -2 ln R (R: mean resultant length), speed and cross terms as sample
// covariance with the heading deviation wrapped to (-pi, pi].
void circular_linear_moments(const std::vector<HeadingSpeed>& samples, Eigen::Vector2d& mean, Eigen::Matrix2d& covariance);

// Density of the semi-wrapped normal at x: sum over k of N(x; mean + (2 pi k, 0), covariance).
double semi_wrapped_density(const HeadingSpeed& x, const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                            int winding_number);

// Mean-shift then EM on the samples. Fewer than 2 samples, or samples that all coincide: no
// components (a mixture needs a spread).
MixtureFit fit_semi_wrapped_mixture(const std::vector<HeadingSpeed>& samples, const CliffOptions& options);

}  // namespace semmap::flow
