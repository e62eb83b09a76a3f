#include "semmap/registration/d2d_registration.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace semmap {

std::optional<OptionError> RegistrationOptions::Validate() const {
  if (resolutions_m.empty()) return OptionError{"resolutions_m", "must hold at least one resolution (got none)"};
  for (double r : resolutions_m) {
    if (!std::isfinite(r)) return OptionError{"resolutions_m", "every resolution must be finite"};
    if (auto e = require_positive("resolutions_m", r)) return e;
  }
  if (auto e = require_in_range("max_iterations", max_iterations, 1, 100000)) return e;
  if (auto e = require_positive("translation_tolerance_m", translation_tolerance_m)) return e;
  if (auto e = require_positive("rotation_tolerance_rad", rotation_tolerance_rad)) return e;
  if (auto e = require_in_range("min_points_per_cell", min_points_per_cell, 3, 1000000)) return e;
  if (auto e = require_in_range("min_eigenvalue_ratio", min_eigenvalue_ratio, 1e-9, 1.0)) return e;
  if (auto e = require_in_range("neighbours", neighbours, 1, 8)) return e;
  if (auto e = require_in_range("min_sigma_fraction", min_sigma_fraction, 0.0, 1.0)) return e;
  if (auto e = require_in_range("outlier_ratio", outlier_ratio, 0.0, 0.99)) return e;
  if (auto e = require_non_negative("max_step_translation_m", max_step_translation_m)) return e;
  if (auto e = require_positive("max_step_rotation_rad", max_step_rotation_rad)) return e;
  if (auto e = require_in_range("coarse_tolerance_factor", coarse_tolerance_factor, 1.0, 1e6)) return e;
  return std::nullopt;
}

NdtGridOptions grid_options_for(const RegistrationOptions& options, double resolution_m) {
  NdtGridOptions g;
  g.resolution_m = resolution_m;
  g.min_points_per_cell = options.min_points_per_cell;
  g.min_eigenvalue_ratio = options.min_eigenvalue_ratio;
  g.min_variance_m2 = (options.min_sigma_fraction * resolution_m) * (options.min_sigma_fraction * resolution_m);
  g.planar = false;  // planar scans (z = 0) are regularised by the eigenvalue clamp
  return g;
}

namespace {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;
// The active parameters (3 planar, 6 in full) on the stack: no heap in the inner loop, and no
// MatrixXd solver instance shared with prebuilt Ceres code (under AddressSanitizer Eigen frees its
// own allocations by hand while Ceres's copy of SelfAdjointEigenSolver<MatrixXd> used plain malloc).
using VectorActive = Eigen::Matrix<double, Eigen::Dynamic, 1, 0, 6, 1>;
#if defined(__SANITIZE_ADDRESS__) && EIGEN_MALLOC_ALREADY_ALIGNED
// The sanitizer build tells Eigen that malloc aligns (cmake/SemmapTargets.cmake): true for 16 bytes.
static_assert(EIGEN_MAX_ALIGN_BYTES <= 16, "EIGEN_MALLOC_ALREADY_ALIGNED=1 needs malloc's 16-byte alignment to be enough");
#endif
using MatrixActive = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, 0, 6, 6>;

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d s;
  s << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return s;
}

Eigen::Matrix3d exp_so3(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity() + skew(w);
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Vector3d log_so3(const Eigen::Matrix3d& r) {
  const Eigen::AngleAxisd aa(r);
  return aa.angle() * aa.axis();
}

// The left increment the derivatives are taken in: p -> R_d(w) p + dt.
Eigen::Isometry3d apply_increment(const Vector6d& dx, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d rd = exp_so3(dx.tail<3>());
  Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
  out.linear() = rd * T.linear();
  out.translation() = rd * T.translation() + dx.head<3>();
  return out;
}

struct Evaluation {
  double cost = 0.0;       // D2D + prior
  double d2d_cost = 0.0;   // D2D only
  Vector6d gradient = Vector6d::Zero();
  Matrix6d hessian = Matrix6d::Zero();
  std::size_t pairs = 0;
};

struct PriorTerm {
  Eigen::Isometry3d T;
  Matrix6d information;
};

class Level {
 public:
  Level(const NdtGrid& source, const NdtGrid& target, const RegistrationOptions& options)
      : source_(source), target_(target), neighbours_(options.neighbours) {
    const double res = target.resolution();
    const double c1 = 10.0 * (1.0 - options.outlier_ratio);
    const double c2 = options.outlier_ratio / (res * res * res);
    if (c2 > 0.0) {
      const double d3 = -std::log(c2);
      d1_ = -std::log(c1 + c2) - d3;
      d2_ = -2.0 * std::log((-std::log(c1 * std::exp(-0.5) + c2) - d3) / d1_);
    } else {
      d1_ = -1.0;
      d2_ = 1.0;
    }
  }

  Evaluation evaluate(const Eigen::Isometry3d& T, bool derivatives, const std::optional<PriorTerm>& prior) const {
    Evaluation ev;
    const Eigen::Matrix3d R = T.linear();
    const Eigen::Vector3d t = T.translation();
    const double res = target_.resolution();
    const bool planar_grid = target_.options().planar;
    const double half_d2 = 0.5 * d2_;
    for (const NdtCell& sc : source_.cells()) {
      const Eigen::Vector3d m = R * sc.mean + t;
      // The 2x2x2 block of target cells whose centres surround m holds its nearest cells.
      const Eigen::Vector3d g = m / res - Eigen::Vector3d::Constant(0.5);
      const Eigen::Vector3i base(static_cast<int>(std::floor(g.x())), static_cast<int>(std::floor(g.y())),
                                 planar_grid ? 0 : static_cast<int>(std::floor(g.z())));
      std::array<const NdtCell*, 8> best{};
      std::array<double, 8> best_d{};
      int nbest = 0;
      const int zmax = planar_grid ? 0 : 1;
      for (int dz = 0; dz <= zmax; ++dz)
        for (int dy = 0; dy <= 1; ++dy)
          for (int dx = 0; dx <= 1; ++dx) {
            const NdtCell* tc = target_.find(base + Eigen::Vector3i(dx, dy, dz));
            if (tc == nullptr) continue;
            const double d = (tc->mean - m).squaredNorm();
            // insertion into the sorted list of the k nearest
            int pos = nbest < neighbours_ ? nbest : neighbours_;
            while (pos > 0 && best_d[static_cast<std::size_t>(pos - 1)] > d) {
              if (pos < neighbours_) {
                best[static_cast<std::size_t>(pos)] = best[static_cast<std::size_t>(pos - 1)];
                best_d[static_cast<std::size_t>(pos)] = best_d[static_cast<std::size_t>(pos - 1)];
              }
              --pos;
            }
            if (pos < neighbours_) {
              best[static_cast<std::size_t>(pos)] = tc;
              best_d[static_cast<std::size_t>(pos)] = d;
              if (nbest < neighbours_) ++nbest;
            }
          }
      if (nbest == 0) continue;
      const Eigen::Matrix3d C = R * sc.covariance * R.transpose();
      for (int k = 0; k < nbest; ++k) {
        const NdtCell& tc = *best[static_cast<std::size_t>(k)];
        const Eigen::Vector3d mu = m - tc.mean;
        const Eigen::Matrix3d Binv = (C + tc.covariance).inverse();
        const Eigen::Vector3d a = Binv * mu;
        const double q = mu.dot(a);
        const double e = std::exp(-half_d2 * q);
        ev.d2d_cost += d1_ * e;
        ++ev.pairs;
        if (!derivatives || e < 1e-12) continue;
        const double coef = -d1_ * half_d2 * e;  // > 0
        Vector6d dq;
        dq.head<3>() = 2.0 * a;
        dq.tail<3>() = 2.0 * (m - C * a).cross(a);
        ev.gradient += coef * dq;
        // The exp() curvature term -(d2/2) dq dq^T; it makes H indefinite far from a match.
        ev.hessian.noalias() -= (coef * half_d2) * (dq * dq.transpose());
        // Positive semi-definite Gauss-Newton part of the Hessian: 2 J^T B^-1 J, J = [I, -[m]x].
        const Eigen::Matrix3d S = skew(m);
        const Eigen::Matrix3d BS = Binv * S;
        ev.hessian.block<3, 3>(0, 0) += (2.0 * coef) * Binv;
        ev.hessian.block<3, 3>(0, 3) -= (2.0 * coef) * BS;
        ev.hessian.block<3, 3>(3, 3) -= (2.0 * coef) * (S * BS);
      }
    }
    ev.cost = ev.d2d_cost;
    if (derivatives) {
      // Only the upper-right translation-rotation block of the Gauss-Newton part was accumulated.
      for (int i = 0; i < 3; ++i)
        for (int j = 0; j < 3; ++j) ev.hessian(3 + i, j) = ev.hessian(j, 3 + i);
    }
    if (prior) {
      const Eigen::Matrix3d Rp = prior->T.linear();
      Vector6d err;
      err.head<3>() = Rp.transpose() * (t - prior->T.translation());
      err.tail<3>() = log_so3(Rp.transpose() * R);
      ev.cost += 0.5 * err.dot(prior->information * err);
      if (derivatives) {
        Matrix6d J = Matrix6d::Zero();
        J.block<3, 3>(0, 0) = Rp.transpose();
        J.block<3, 3>(0, 3) = -Rp.transpose() * skew(t);
        J.block<3, 3>(3, 3) = R.transpose();
        ev.gradient += J.transpose() * (prior->information * err);
        ev.hessian += J.transpose() * prior->information * J;
      }
    }
    return ev;
  }

 private:
  const NdtGrid& source_;
  const NdtGrid& target_;
  int neighbours_;
  double d1_ = -1.0;
  double d2_ = 1.0;
};

Matrix6d to_right_perturbation(const Matrix6d& cov_left, const Eigen::Isometry3d& T) {
  const Eigen::Matrix3d Rt = T.linear().transpose();
  Matrix6d A = Matrix6d::Zero();
  A.block<3, 3>(0, 0) = Rt;
  A.block<3, 3>(0, 3) = -Rt * skew(T.translation());
  A.block<3, 3>(3, 3) = Rt;
  return A * cov_left * A.transpose();
}

}  // namespace

RegistrationResult register_d2d(std::span<const NdtGrid> source_grids, std::span<const NdtGrid> target_grids,
                                const Eigen::Isometry3d& initial_T_target_source, const RegistrationOptions& options,
                                const std::optional<RegistrationPrior>& prior) {
  RegistrationResult result;
  result.T_target_source = initial_T_target_source;
  if (auto e = options.Validate()) {
    result.message = "invalid options: " + e->field + " " + e->rule;
    return result;
  }
  if (source_grids.size() != target_grids.size() || source_grids.empty()) {
    result.message = "need one source and one target grid per resolution";
    return result;
  }
  if (!initial_T_target_source.matrix().allFinite()) {
    result.message = "initial transform is not finite";
    return result;
  }
  std::optional<PriorTerm> prior_term;
  if (prior) {
    const Eigen::LDLT<Matrix6d> ldlt(prior->covariance);
    if (!prior->covariance.allFinite() || ldlt.info() != Eigen::Success || !ldlt.isPositive() ||
        (ldlt.vectorD().array() <= 0.0).any()) {
      result.message = "prior covariance is not positive definite";
      return result;
    }
    prior_term = PriorTerm{prior->T_target_source, ldlt.solve(Matrix6d::Identity())};
    prior_term->information = 0.5 * (prior_term->information + prior_term->information.transpose()).eval();
  }
  std::vector<int> active = options.planar ? std::vector<int>{0, 1, 5} : std::vector<int>{0, 1, 2, 3, 4, 5};
  const auto n = static_cast<Eigen::Index>(active.size());

  Eigen::Isometry3d T = initial_T_target_source;
  bool any_level = false;
  bool last_converged = false;
  Evaluation final_eval;
  std::string message;
  for (std::size_t li = 0; li < source_grids.size(); ++li) {
    const NdtGrid& sg = source_grids[li];
    const NdtGrid& tg = target_grids[li];
    if (sg.resolution() != tg.resolution()) {
      result.message = "source and target grids differ in resolution at level " + std::to_string(li);
      return result;
    }
    if (sg.empty() || tg.empty()) {
      message = "no cells at resolution " + std::to_string(tg.resolution());
      last_converged = false;
      continue;
    }
    const Level level(sg, tg, options);
    const double max_dt = options.max_step_translation_m > 0.0 ? options.max_step_translation_m : 0.5 * tg.resolution();
    Evaluation ev = level.evaluate(T, true, prior_term);
    if (ev.pairs == 0) {
      message = "no overlapping cells at resolution " + std::to_string(tg.resolution());
      last_converged = false;
      continue;
    }
    any_level = true;
    bool level_converged = false;
    // Coarse levels only have to land in the basin of the next one: looser tolerances there.
    const double tol_scale = li + 1 < source_grids.size() ? options.coarse_tolerance_factor : 1.0;
    for (int it = 0; it < options.max_iterations; ++it) {
      ++result.iterations;
      VectorActive g(n);
      MatrixActive H(n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        g[i] = ev.gradient[active[static_cast<std::size_t>(i)]];
        for (Eigen::Index j = 0; j < n; ++j)
          H(i, j) = ev.hessian(active[static_cast<std::size_t>(i)], active[static_cast<std::size_t>(j)]);
      }
      // Make H positive definite: clamp its eigenvalues.
      Eigen::SelfAdjointEigenSolver<MatrixActive> es(H);
      VectorActive lambda = es.eigenvalues();
      const double lmax = std::max(lambda.cwiseAbs().maxCoeff(), 1e-12);
      for (Eigen::Index i = 0; i < n; ++i) lambda[i] = std::max(std::abs(lambda[i]), 1e-4 * lmax);
      const VectorActive step_r = -(es.eigenvectors() * (es.eigenvectors().transpose() * g).cwiseQuotient(lambda));
      Vector6d step = Vector6d::Zero();
      for (Eigen::Index i = 0; i < n; ++i) step[active[static_cast<std::size_t>(i)]] = step_r[i];
      double scale = 1.0;
      const double tn = step.head<3>().norm(), rn = step.tail<3>().norm();
      if (tn > max_dt) scale = std::min(scale, max_dt / tn);
      if (rn > options.max_step_rotation_rad) scale = std::min(scale, options.max_step_rotation_rad / rn);
      step *= scale;
      const double slope = ev.gradient.dot(step);
      if (!(slope < 0.0)) {
        level_converged = true;
        message = "stationary point";
        break;
      }
      double alpha = 1.0;
      bool accepted = false;
      Eigen::Isometry3d T_new = T;
      for (int ls = 0; ls < 12; ++ls) {
        T_new = apply_increment(alpha * step, T);
        const Evaluation trial = level.evaluate(T_new, false, prior_term);
        if (trial.pairs > 0 && trial.cost <= ev.cost + 1e-4 * alpha * slope) {
          accepted = true;
          break;
        }
        alpha *= 0.5;
        // A trial step below the tolerances cannot change the answer: stop halving.
        if (alpha * scale * tn < tol_scale * options.translation_tolerance_m &&
            alpha * scale * rn < tol_scale * options.rotation_tolerance_rad)
          break;
      }
      if (!accepted) {
        level_converged = true;  // no descent along a descent direction: a minimum to numerical precision
        message = "line search found no decrease (at a minimum)";
        break;
      }
      T = T_new;
      ev = level.evaluate(T, true, prior_term);
      // Converged when the full Newton step (not the line-search fraction of it) is below tolerance.
      if (step.head<3>().norm() < tol_scale * options.translation_tolerance_m &&
          step.tail<3>().norm() < tol_scale * options.rotation_tolerance_rad) {
        level_converged = true;
        message = "step below tolerances";
        break;
      }
      message = "iteration limit";
    }
    last_converged = level_converged;
    final_eval = ev;
  }
  result.T_target_source = T;
  if (!any_level) {
    result.converged = false;
    result.message = message.empty() ? "nothing to register" : message;
    return result;
  }
  result.converged = last_converged;
  result.message = message;
  result.score = -final_eval.d2d_cost;
  result.pairs = final_eval.pairs;
  MatrixActive H(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      H(i, j) = final_eval.hessian(active[static_cast<std::size_t>(i)], active[static_cast<std::size_t>(j)]);
  const Eigen::LDLT<MatrixActive> ldlt(H);
  if (ldlt.info() == Eigen::Success && ldlt.isPositive() && (ldlt.vectorD().array() > 0.0).all()) {
    const MatrixActive Hinv = ldlt.solve(MatrixActive::Identity(n, n));
    Matrix6d cov = Matrix6d::Zero();
    for (Eigen::Index i = 0; i < n; ++i)
      for (Eigen::Index j = 0; j < n; ++j)
        cov(active[static_cast<std::size_t>(i)], active[static_cast<std::size_t>(j)]) = Hinv(i, j);
    result.covariance = to_right_perturbation(cov, T);
  } else {
    result.covariance = Matrix6d::Zero();  // singular Hessian: report "unknown" as infinite variances
    result.covariance.diagonal().setConstant(std::numeric_limits<double>::infinity());
  }
  return result;
}

RegistrationResult register_d2d(const PointCloud& source, const PointCloud& target,
                                const Eigen::Isometry3d& initial_T_target_source, const RegistrationOptions& options,
                                const std::optional<RegistrationPrior>& prior) {
  RegistrationResult result;
  result.T_target_source = initial_T_target_source;
  if (auto e = options.Validate()) {
    result.message = "invalid options: " + e->field + " " + e->rule;
    return result;
  }
  std::vector<NdtGrid> sg, tg;
  sg.reserve(options.resolutions_m.size());
  tg.reserve(options.resolutions_m.size());
  for (double r : options.resolutions_m) {
    const NdtGridOptions go = grid_options_for(options, r);
    sg.emplace_back(source, go);
    tg.emplace_back(target, go);
    if (sg.back().finite_points() == 0 || tg.back().finite_points() == 0) {
      result.message = sg.back().finite_points() == 0 ? "source cloud has no finite points"
                                                      : "target cloud has no finite points";
      return result;
    }
  }
  return register_d2d(sg, tg, initial_T_target_source, options, prior);
}

}  // namespace semmap
