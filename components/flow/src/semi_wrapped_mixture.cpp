// Mean-shift and EM on the cylinder (heading on the circle, speed on the line), following the
// reference implementation (Kucner's CLiFF-map-matlab: Batch/MeanShift2Dv.m, Batch/EMv.m); where
// this differs it says so (docs/methods/flow.md).
#include "semmap/flow/semi_wrapped_mixture.hpp"

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <algorithm>
#include <cmath>
#include <limits>

namespace semmap::flow {
namespace {

constexpr double kTwoPi = 2.0 * M_PI;
constexpr double kTinyVariance = 1e-10;   // below: a degenerate cluster (the reference's 10^-10)
constexpr double kDropVariance = 1e-9;    // EM drops a component this narrow (the reference's 10^-9)

double wrap_two_pi(double a) {
  double w = std::fmod(a, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  return w >= kTwoPi ? 0.0 : w;
}

double wrap_pi(double a) {
  double w = std::fmod(a + M_PI, kTwoPi);
  if (w < 0.0) w += kTwoPi;
  return w - M_PI;
}

bool positive_definite(const Eigen::Matrix2d& c) {
  return std::isfinite(c(0, 0)) && std::isfinite(c(1, 1)) && std::isfinite(c(0, 1)) && c(0, 0) > 0.0 &&
         c(0, 0) * c(1, 1) - c(0, 1) * c(1, 0) > 0.0;
}

// Reciprocal condition number in the 1-norm (MATLAB's rcond, exact for 2x2).
double reciprocal_condition(const Eigen::Matrix2d& c) {
  const double det = c.determinant();
  if (!std::isfinite(det) || det == 0.0) return 0.0;
  const Eigen::Matrix2d inv = c.inverse();
  const double norm = std::max(std::abs(c(0, 0)) + std::abs(c(1, 0)), std::abs(c(0, 1)) + std::abs(c(1, 1)));
  const double norm_inv = std::max(std::abs(inv(0, 0)) + std::abs(inv(1, 0)), std::abs(inv(0, 1)) + std::abs(inv(1, 1)));
  return 1.0 / (norm * norm_inv);
}

// A bivariate normal with its inverse and normaliser computed once.
struct Normal2 {
  Eigen::Vector2d mean;
  Eigen::Matrix2d inverse;
  double scale = 0.0;  // 1 / (2 pi sqrt(det))

  Normal2(const Eigen::Vector2d& m, const Eigen::Matrix2d& c) : mean(m) {
    const double det = c.determinant();
    if (det > 0.0 && std::isfinite(det)) {
      inverse = c.inverse();
      scale = 1.0 / (kTwoPi * std::sqrt(det));
    } else {
      inverse.setZero();
    }
  }
  double operator()(const Eigen::Vector2d& x) const {
    if (scale == 0.0) return 0.0;
    const Eigen::Vector2d d = x - mean;
    return scale * std::exp(-0.5 * d.dot(inverse * d));
  }
};

struct Cluster {
  Eigen::Vector2d mode;                // mean-shift mode (initial EM mean)
  std::vector<std::size_t> members;
};

// The kernel covariance: the reference's automatic rule puts Silverman's (4 v^5 / 3n)^(1/5) of
// each variance v of the whole location straight on the kernel's diagonal.
Eigen::Vector2d kernel_variances(const std::vector<HeadingSpeed>& data, const CliffOptions& options) {
  if (options.bandwidth_heading_rad > 0.0) {
    return {options.bandwidth_heading_rad * options.bandwidth_heading_rad,
            options.bandwidth_speed_mps * options.bandwidth_speed_mps};
  }
  Eigen::Vector2d mean;
  Eigen::Matrix2d cov;
  circular_linear_moments(data, mean, cov);
  const double n = static_cast<double>(data.size());
  Eigen::Vector2d h;
  for (int i = 0; i < 2; ++i) {
    const double v = std::isfinite(cov(i, i)) ? std::max(cov(i, i), 0.0) : 0.0;
    h[i] = std::pow(4.0 * std::pow(v, 5.0) / (3.0 * n), 0.2);
  }
  if (h[0] < std::numeric_limits<double>::epsilon() || h[1] < std::numeric_limits<double>::epsilon()) {
    h.array() += 1e-10;
  }
  return h;
}

// Kernel weight of a sample at (|wrapped heading difference|, |speed difference|) d from the
// current point: the kernel (diagonal) summed over the windings, as the reference does.
// d_heading is in [0, pi]: the windings k != 0 are at least pi away and are skipped where they
// cannot reach (exp(-40) next to the k = 0 term's order of magnitude).
double kernel_weight(double d_heading, double d_speed, const Eigen::Vector2d& h, int winding, bool wraps_reach) {
  double w = std::exp(-0.5 * (d_heading * d_heading / h[0] + d_speed * d_speed / h[1]));
  if (!wraps_reach) return w;
  for (int k = -winding; k <= winding; ++k) {
    if (k == 0) continue;
    const double a = d_heading - kTwoPi * k;
    w += std::exp(-0.5 * (a * a / h[0] + d_speed * d_speed / h[1]));
  }
  return w;  // the constant normaliser cancels in the weighted means
}

std::vector<Cluster> mean_shift(const std::vector<HeadingSpeed>& data, const Eigen::Vector2d& h, const CliffOptions& options,
                                int& modes_found) {
  const std::size_t n = data.size();
  std::vector<Eigen::Vector2d> modes(n);
  const double stop_heading = h[0] * options.mean_shift_stop_fraction;
  const double stop_speed = h[1] * options.mean_shift_stop_fraction;
  const bool wraps_reach = M_PI * M_PI / (2.0 * h[0]) < 40.0;
  std::vector<double> sines(n), cosines(n);
  for (std::size_t i = 0; i < n; ++i) {
    sines[i] = std::sin(data[i][0]);
    cosines[i] = std::cos(data[i][0]);
  }
  for (std::size_t i = 0; i < n; ++i) {
    Eigen::Vector2d x = data[i];
    for (int it = 0; it < options.mean_shift_max_iterations; ++it) {
      double sw = 0.0, ss = 0.0, sc = 0.0, sr = 0.0;
      for (std::size_t s = 0; s < n; ++s) {
        const double w = kernel_weight(std::abs(wrap_pi(x[0] - data[s][0])), std::abs(x[1] - data[s][1]), h,
                                       options.winding_number, wraps_reach);
        sw += w;
        ss += w * sines[s];
        sc += w * cosines[s];
        sr += w * data[s][1];
      }
      if (!(sw > 0.0)) break;  // every sample beyond the kernel's numeric reach: x is its own mode
      const Eigen::Vector2d next(wrap_two_pi(std::atan2(ss, sc)), sr / sw);
      const bool converged = std::abs(wrap_pi(next[0] - x[0])) < stop_heading && std::abs(next[1] - x[1]) < stop_speed;
      x = next;
      if (converged) break;
    }
    modes[i] = x;
  }
  // Modes closer than 10 stop steps in both coordinates are one cluster (the reference's rule);
  // a cluster's mode is the circular-linear centroid of its members' modes.
  std::vector<Cluster> clusters;
  for (std::size_t i = 0; i < n; ++i) {
    bool found = false;
    for (Cluster& c : clusters) {
      if (std::abs(wrap_pi(c.mode[0] - modes[i][0])) < 10.0 * stop_heading && std::abs(c.mode[1] - modes[i][1]) < 10.0 * stop_speed) {
        c.members.push_back(i);
        double ss = 0.0, sc = 0.0, sr = 0.0;
        for (std::size_t m : c.members) {
          ss += std::sin(modes[m][0]);
          sc += std::cos(modes[m][0]);
          sr += modes[m][1];
        }
        c.mode = {wrap_two_pi(std::atan2(ss, sc)), sr / static_cast<double>(c.members.size())};
        found = true;
        break;
      }
    }
    if (!found) clusters.push_back({modes[i], {i}});
  }
  modes_found = static_cast<int>(clusters.size());
  // Single-sample clusters say nothing about a spread: dropped, as in the reference.
  clusters.erase(std::remove_if(clusters.begin(), clusters.end(), [](const Cluster& c) { return c.members.size() <= 1; }),
                 clusters.end());
  return clusters;
}


struct Mixture {
  std::vector<Eigen::Vector2d> means;
  std::vector<Eigen::Matrix2d> covs;
  std::vector<double> weights;
  std::size_t size() const { return means.size(); }
  void erase(std::size_t j) {
    means.erase(means.begin() + static_cast<std::ptrdiff_t>(j));
    covs.erase(covs.begin() + static_cast<std::ptrdiff_t>(j));
    weights.erase(weights.begin() + static_cast<std::ptrdiff_t>(j));
  }
  void normalise_weights() {
    double sum = 0.0;
    for (double w : weights) sum += w;
    for (double& w : weights) w = sum > 0.0 ? w / sum : 1.0 / static_cast<double>(weights.size());
  }
};

// Local maxima of a two-component mixture along its ridgeline (Ray & Lindsay 2005: every mode of
// the mixture lies on it), the second mean unwrapped next to the first. One: the pair is one flow.
int ridgeline_modes(const Eigen::Vector2d& m1, const Eigen::Matrix2d& c1, double w1, Eigen::Vector2d m2,
                    const Eigen::Matrix2d& c2, double w2) {
  m2[0] = m1[0] + wrap_pi(m2[0] - m1[0]);
  const Eigen::Matrix2d i1 = c1.inverse(), i2 = c2.inverse();
  const Normal2 n1(m1, c1), n2(m2, c2);
  constexpr int kSteps = 100;
  std::vector<double> f(kSteps + 1);
  for (int s = 0; s <= kSteps; ++s) {
    const double a = static_cast<double>(s) / kSteps;
    const Eigen::Matrix2d inv = (1.0 - a) * i1 + a * i2;
    const Eigen::Vector2d x = inv.inverse() * ((1.0 - a) * i1 * m1 + a * i2 * m2);
    f[static_cast<std::size_t>(s)] = w1 * n1(x) + w2 * n2(x);
  }
  int modes = 0;
  for (std::size_t s = 0; s < f.size(); ++s) {
    const bool above_left = s == 0 || f[s] > f[s - 1];
    const bool above_right = s + 1 == f.size() || f[s] >= f[s + 1];
    modes += above_left && above_right;
  }
  return modes;
}

// Merges the closest pair of components whose mixture has one mode, by matching the pair's first
// two moments. Returns false when no pair is unimodal.
bool merge_closest_unimodal_pair(Mixture& mix) {
  double best = std::numeric_limits<double>::infinity();
  std::size_t bi = 0, bj = 0;
  for (std::size_t i = 0; i < mix.size(); ++i) {
    for (std::size_t j = i + 1; j < mix.size(); ++j) {
      if (ridgeline_modes(mix.means[i], mix.covs[i], mix.weights[i], mix.means[j], mix.covs[j], mix.weights[j]) != 1) continue;
      const double d = std::hypot(wrap_pi(mix.means[i][0] - mix.means[j][0]), mix.means[i][1] - mix.means[j][1]);
      if (d < best) {
        best = d;
        bi = i;
        bj = j;
      }
    }
  }
  if (!std::isfinite(best)) return false;
  const double wi = mix.weights[bi], wj = mix.weights[bj], w = wi + wj;
  const Eigen::Vector2d mi = mix.means[bi];
  Eigen::Vector2d mj = mix.means[bj];
  mj[0] = mi[0] + wrap_pi(mj[0] - mi[0]);
  const Eigen::Vector2d m = (wi * mi + wj * mj) / w;
  const Eigen::Vector2d di = mi - m, dj = mj - m;
  mix.covs[bi] = (wi * (mix.covs[bi] + di * di.transpose()) + wj * (mix.covs[bj] + dj * dj.transpose())) / w;
  mix.means[bi] = {wrap_two_pi(m[0]), m[1]};
  mix.weights[bi] = w;
  mix.erase(bj);
  return true;
}

// EM on the semi-wrapped mixture (the reference's EMv.m): responsibilities over components and
// windings, means and covariances over the unwrapped copies, components that collapse dropped.
// At convergence, unimodal pairs are merged and EM goes on (see merge_closest_unimodal_pair).
void run_em(const std::vector<HeadingSpeed>& data, const std::vector<Eigen::Vector2d>& start_means,
            const std::vector<Eigen::Matrix2d>& start_covs, const CliffOptions& options, MixtureFit& fit) {
  const std::size_t n = data.size();
  const int windings = 2 * options.winding_number + 1;
  Mixture mix{start_means, start_covs, std::vector<double>(start_means.size(), 1.0 / static_cast<double>(start_means.size()))};
  std::vector<double> resp;  // n x components x windings
  std::vector<Eigen::Vector2d> shifts;
  for (int l = 0; l < windings; ++l) shifts.emplace_back(kTwoPi * (l - options.winding_number), 0.0);
  double old_log_likelihood = 0.0;
  double delta = std::numeric_limits<double>::infinity();
  int iteration = 0;
  while (iteration < options.em_max_iterations) {
    const std::size_t k_count = mix.size();
    resp.assign(n * k_count * static_cast<std::size_t>(windings), 0.0);
    auto r = [&](std::size_t i, std::size_t j, int l) -> double& {
      return resp[(i * k_count + j) * static_cast<std::size_t>(windings) + static_cast<std::size_t>(l)];
    };
    for (std::size_t j = 0; j < k_count; ++j) {  // E step
      const Normal2 normal(mix.means[j], mix.covs[j]);
      for (std::size_t i = 0; i < n; ++i) {
        for (int l = 0; l < windings; ++l) {
          const double v = mix.weights[j] * normal(data[i] - shifts[static_cast<std::size_t>(l)]);
          r(i, j, l) = v < std::numeric_limits<double>::epsilon() ? 0.0 : v;
        }
      }
    }
    for (std::size_t i = 0; i < n; ++i) {
      double sum = 0.0;
      for (std::size_t j = 0; j < k_count; ++j)
        for (int l = 0; l < windings; ++l) sum += r(i, j, l);
      for (std::size_t j = 0; j < k_count; ++j)
        for (int l = 0; l < windings; ++l) r(i, j, l) = sum > 0.0 ? r(i, j, l) / sum : 0.0;
    }
    for (std::size_t j = 0; j < k_count; ++j) {  // M step
      double total = 0.0;
      Eigen::Vector2d m = Eigen::Vector2d::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        for (int l = 0; l < windings; ++l) {
          m += r(i, j, l) * (data[i] - shifts[static_cast<std::size_t>(l)]);
          total += r(i, j, l);
        }
      }
      m /= total;  // total 0: NaN, and the component is dropped below
      Eigen::Matrix2d c = Eigen::Matrix2d::Zero();
      for (std::size_t i = 0; i < n; ++i) {
        for (int l = 0; l < windings; ++l) {
          const Eigen::Vector2d d = data[i] - m - shifts[static_cast<std::size_t>(l)];
          c += r(i, j, l) * d * d.transpose();
        }
      }
      mix.means[j] = m;
      mix.covs[j] = c / total;
      mix.weights[j] = total / static_cast<double>(n);
    }
    // Keep the covariances invertible; drop components that collapsed or went NaN.
    bool dropped = false;
    for (std::size_t j = mix.size(); j-- > 0;) {
      Eigen::Matrix2d& c = mix.covs[j];
      if ((!positive_definite(c) && c(0, 0) > kTinyVariance && c(1, 1) > kTinyVariance) || reciprocal_condition(c) < 1e-10) {
        c += Eigen::Matrix2d::Identity() * 1e-10;
      }
      const bool nan = !c.allFinite() || !mix.means[j].allFinite();
      if (nan || c(0, 0) < kDropVariance || c(1, 1) < kDropVariance) {
        mix.erase(j);
        dropped = true;
      }
    }
    ++iteration;
    if (mix.size() == 0) break;
    if (dropped) mix.normalise_weights();
    for (Eigen::Vector2d& m : mix.means) m[0] = wrap_two_pi(m[0]);
    std::vector<Normal2> normals;
    for (std::size_t j = 0; j < mix.size(); ++j) normals.emplace_back(mix.means[j], mix.covs[j]);
    double log_likelihood = 0.0;
    for (std::size_t i = 0; i < n; ++i) {
      double density = 0.0;
      for (std::size_t j = 0; j < mix.size(); ++j)
        for (const Eigen::Vector2d& shift : shifts) density += mix.weights[j] * normals[j](data[i] - shift);
      // A sample no component reaches would make the likelihood -inf and the stop test NaN.
      log_likelihood += std::log(std::max(density, std::numeric_limits<double>::min()));
    }
    delta = dropped ? std::numeric_limits<double>::infinity() : old_log_likelihood - log_likelihood;
    old_log_likelihood = log_likelihood;
    fit.log_likelihood = log_likelihood;
    if (std::abs(delta) <= options.em_epsilon) {
      if (options.merge_unimodal_pairs && merge_closest_unimodal_pair(mix)) {
        ++fit.merges;
        delta = std::numeric_limits<double>::infinity();
        continue;
      }
      break;
    }
  }
  fit.em_iterations = iteration;
  fit.em_converged = std::abs(delta) <= options.em_epsilon;
  // Out of iterations: still no unimodal pairs in the result.
  while (options.merge_unimodal_pairs && !fit.em_converged && mix.size() > 1 && merge_closest_unimodal_pair(mix)) ++fit.merges;
  for (std::size_t j = 0; j < mix.size(); ++j) {
    CliffComponent c;
    c.weight = std::clamp(mix.weights[j], 0.0, 1.0);  // a sum of shares can round past 1
    c.heading_rad = mix.means[j][0];
    c.speed_mps = mix.means[j][1];
    c.covariance = 0.5 * (mix.covs[j] + mix.covs[j].transpose());
    fit.components.push_back(c);
  }
  std::stable_sort(fit.components.begin(), fit.components.end(),
                   [](const CliffComponent& a, const CliffComponent& b) { return a.weight > b.weight; });
}

}  // namespace

void circular_linear_moments(const std::vector<HeadingSpeed>& samples, Eigen::Vector2d& mean, Eigen::Matrix2d& covariance) {
  const double n = static_cast<double>(samples.size());
  double c = 0.0, s = 0.0, r = 0.0;
  for (const HeadingSpeed& x : samples) {
    c += std::cos(x[0]);
    s += std::sin(x[0]);
    r += x[1];
  }
  c /= n;
  s /= n;
  r /= n;
  const double resultant = std::sqrt(c * c + s * s);
  mean = {wrap_two_pi(std::atan2(s, c)), r};
  double speed_var = 0.0, cross = 0.0;
  for (const HeadingSpeed& x : samples) {
    speed_var += (x[1] - r) * (x[1] - r);
    cross += (x[1] - r) * wrap_pi(x[0] - mean[0]);
  }
  const double dof = n > 1.0 ? n - 1.0 : 1.0;
  // -2 ln R: the wrapped normal's variance for mean resultant length R (0 when all agree).
  const double heading_var = resultant > 0.0 ? std::max(0.0, -2.0 * std::log(std::min(resultant, 1.0))) : 
                                               std::numeric_limits<double>::infinity();
  covariance << heading_var, cross / dof, cross / dof, speed_var / dof;
}

double semi_wrapped_density(const HeadingSpeed& x, const Eigen::Vector2d& mean, const Eigen::Matrix2d& covariance,
                            int winding_number) {
  const Normal2 normal(mean, covariance);
  double p = 0.0;
  for (int k = -winding_number; k <= winding_number; ++k) p += normal(x - Eigen::Vector2d(kTwoPi * k, 0.0));
  return p;
}

MixtureFit fit_semi_wrapped_mixture(const std::vector<HeadingSpeed>& samples_in, const CliffOptions& options) {
  MixtureFit fit;
  if (samples_in.size() < 2) return fit;
  std::vector<HeadingSpeed> data(samples_in);
  for (HeadingSpeed& x : data) x[0] = wrap_two_pi(x[0]);
  const Eigen::Vector2d h = kernel_variances(data, options);
  std::vector<Cluster> clusters = mean_shift(data, h, options, fit.mean_shift_modes);

  // Keep clusters whose own moments give a proper covariance (the reference drops the others).
  std::vector<Eigen::Vector2d> means;
  std::vector<Eigen::Matrix2d> covs;
  for (const Cluster& c : clusters) {
    std::vector<HeadingSpeed> members;
    for (std::size_t m : c.members) members.push_back(data[m]);
    Eigen::Vector2d mle_mean;
    Eigen::Matrix2d mle_cov;
    circular_linear_moments(members, mle_mean, mle_cov);
    if (!positive_definite(mle_cov) || !(mle_cov(0, 0) > kTinyVariance) || !(mle_cov(1, 1) > kTinyVariance)) continue;
    means.push_back(c.mode);
    // EM starts narrow: a tenth of the decade of each variance (the reference's start).
    covs.push_back(Eigen::Vector2d(std::pow(10.0, std::floor(std::log10(mle_cov(0, 0))) - 1.0),
                                   std::pow(10.0, std::floor(std::log10(mle_cov(1, 1))) - 1.0))
                       .asDiagonal());
  }
  if (means.empty()) return fit;

  run_em(data, means, covs, options, fit);
  return fit;
}

}  // namespace semmap::flow
