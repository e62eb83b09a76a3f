#include "semmap/pose_graph/pose_graph_optimizer.hpp"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>
#include <unordered_map>
#include <vector>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>
#include <Eigen/Geometry>

#include "semmap/pose_graph/initialization.hpp"
#include "semmap/pose_graph/se_sync_cost.hpp"

namespace semmap::pose_graph {

namespace {

template <typename T>
T normalize_angle(const T& a) {
  using std::atan2;
  using std::cos;
  using std::sin;
  return atan2(sin(a), cos(a));
}

// Upper-triangular whitening factor W with W^T W = I (so |W e|^2 = e^T I e).
Eigen::MatrixXd whitening(const Eigen::MatrixXd& information) {
  Eigen::LLT<Eigen::MatrixXd> llt(information);
  return llt.matrixU();
}

// ---- stage 1: g2o residuals.
struct G2oSe2Error {
  G2oSe2Error(double x, double y, double theta, const Eigen::Matrix3d& w) : x_(x), y_(y), theta_(theta), w_(w) {}
  template <typename T>
  bool operator()(const T* pi, const T* pj, T* residual) const {
    using std::cos;
    using std::sin;
    const T ci = cos(pi[2]), si = sin(pi[2]);
    const T dx = pj[0] - pi[0], dy = pj[1] - pi[1];
    const T lx = ci * dx + si * dy - T(x_);  // R_i^T (t_j - t_i) - t_ij
    const T ly = -si * dx + ci * dy - T(y_);
    const double cm = std::cos(theta_), sm = std::sin(theta_);
    Eigen::Matrix<T, 3, 1> e;
    e(0) = cm * lx + sm * ly;  // R_ij^T (...)
    e(1) = -sm * lx + cm * ly;
    e(2) = normalize_angle(pj[2] - pi[2] - T(theta_));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = w_.cast<T>() * e;
    return true;
  }
  double x_, y_, theta_;
  Eigen::Matrix3d w_;
};

struct G2oSe3Error {
  G2oSe3Error(const Eigen::Isometry3d& m, const Eigen::Matrix<double, 6, 6>& w)
      : t_(m.translation()), q_(Eigen::Quaterniond(m.linear()).normalized()), w_(w) {}
  template <typename T>
  bool operator()(const T* ti_p, const T* qi_p, const T* tj_p, const T* qj_p, T* residual) const {
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> ti(ti_p), tj(tj_p);
    Eigen::Map<const Eigen::Quaternion<T>> qi(qi_p), qj(qj_p);
    const Eigen::Quaternion<T> qm = q_.cast<T>();
    const Eigen::Quaternion<T> qi_inv = qi.conjugate();
    const Eigen::Matrix<T, 3, 1> t_rel = qi_inv * (tj - ti);
    const Eigen::Quaternion<T> q_rel = qi_inv * qj;
    Eigen::Quaternion<T> q_delta = qm.conjugate() * q_rel;
    if (q_delta.w() < T(0)) q_delta.coeffs() = -q_delta.coeffs();  // g2o's canonical sign
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = qm.conjugate() * (t_rel - t_.cast<T>());
    e.template tail<3>() = q_delta.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = w_.cast<T>() * e;
    return true;
  }
  Eigen::Vector3d t_;
  Eigen::Quaterniond q_;
  Eigen::Matrix<double, 6, 6> w_;
};

// ---- stage 2: SE-Sync residuals.
struct SeSyncSe2Error {
  SeSyncSe2Error(const Eigen::Isometry3d& m, SeSyncWeights w)
      : x_(m.translation().x()), y_(m.translation().y()),
        c_(m.linear()(0, 0)), s_(m.linear()(1, 0)), sk_(std::sqrt(w.kappa)), st_(std::sqrt(w.tau)) {}
  template <typename T>
  bool operator()(const T* pi, const T* pj, T* r) const {
    using std::cos;
    using std::sin;
    const T ci = cos(pi[2]), si = sin(pi[2]), cj = cos(pj[2]), sj = sin(pj[2]);
    // R_i R_ij has first column (ci c - si s, si c + ci s); R_j - R_i R_ij has 2 distinct entries, each twice.
    const T a = cj - (ci * c_ - si * s_);
    const T b = sj - (si * c_ + ci * s_);
    const double root2 = std::sqrt(2.0);
    r[0] = T(sk_ * root2) * a;
    r[1] = T(sk_ * root2) * b;
    r[2] = T(st_) * (pj[0] - pi[0] - (ci * x_ - si * y_));
    r[3] = T(st_) * (pj[1] - pi[1] - (si * x_ + ci * y_));
    return true;
  }
  double x_, y_, c_, s_, sk_, st_;
};

struct SeSyncSe3Error {
  SeSyncSe3Error(const Eigen::Isometry3d& m, SeSyncWeights w)
      : t_(m.translation()), r_(m.linear()), sk_(std::sqrt(w.kappa)), st_(std::sqrt(w.tau)) {}
  template <typename T>
  bool operator()(const T* ti_p, const T* qi_p, const T* tj_p, const T* qj_p, T* residual) const {
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> ti(ti_p), tj(tj_p);
    Eigen::Map<const Eigen::Quaternion<T>> qi(qi_p), qj(qj_p);
    const Eigen::Matrix<T, 3, 3> Ri = qi.toRotationMatrix();
    const Eigen::Matrix<T, 3, 3> Rj = qj.toRotationMatrix();
    const Eigen::Matrix<T, 3, 3> dr = Rj - Ri * r_.cast<T>();
    for (int c = 0; c < 3; ++c) {
      for (int rr = 0; rr < 3; ++rr) residual[3 * c + rr] = T(sk_) * dr(rr, c);
    }
    const Eigen::Matrix<T, 3, 1> dt = tj - ti - Ri * t_.cast<T>();
    for (int k = 0; k < 3; ++k) residual[9 + k] = T(st_) * dt(k);
    return true;
  }
  Eigen::Vector3d t_;
  Eigen::Matrix3d r_;
  double sk_, st_;
};

// Closed-form SE-Sync residual of one 3D edge on the [t, R] pose blocks (se_sync_cost.hpp).
class SeSyncSe3Analytic final : public ceres::SizedCostFunction<kSe3BlockSize, kSe3BlockSize, kSe3BlockSize> {
 public:
  SeSyncSe3Analytic(const Eigen::Isometry3d& T_i_j, SeSyncWeights w) : T_i_j_(T_i_j), w_(w) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    se_sync_se3_residual(parameters[0], parameters[1], T_i_j_, w_, residuals,
                         jacobians != nullptr ? jacobians[0] : nullptr, jacobians != nullptr ? jacobians[1] : nullptr);
    return true;
  }

 private:
  Eigen::Isometry3d T_i_j_;
  SeSyncWeights w_;
};

// R^3 x SO(3) on the [t, R] block, right perturbation R Exp(w): R stays a rotation to rounding, with no
// normalisation step and no quaternion sign to care about.
class Se3BlockManifold final : public ceres::Manifold {
 public:
  int AmbientSize() const override { return kSe3BlockSize; }
  int TangentSize() const override { return kSe3TangentSize; }
  bool Plus(const double* x, const double* delta, double* x_plus_delta) const override {
    se3_block_plus(x, delta, x_plus_delta);
    return true;
  }
  bool PlusJacobian(const double* x, double* jacobian) const override {
    se3_block_plus_jacobian(x, jacobian);
    return true;
  }
  bool Minus(const double* y, const double* x, double* y_minus_x) const override {
    for (int k = 0; k < 3; ++k) y_minus_x[k] = y[k] - x[k];
    const Eigen::Matrix3d Rx = Eigen::Map<const Eigen::Matrix3d>(x + 3);
    const Eigen::Matrix3d Ry = Eigen::Map<const Eigen::Matrix3d>(y + 3);
    const Eigen::AngleAxisd aa(Eigen::Matrix3d(Rx.transpose() * Ry));
    Eigen::Map<Eigen::Vector3d> w(y_minus_x + 3);
    w = aa.angle() * aa.axis();
    return true;
  }
  // At y = x: the left inverse of PlusJacobian. Its rotation columns vec(R [e_k]x) are orthogonal with
  // squared norm 2, so the inverse is their transpose / 2.
  bool MinusJacobian(const double* x, double* jacobian) const override {
    Eigen::Matrix<double, kSe3BlockSize, kSe3TangentSize, Eigen::RowMajor> plus;
    se3_block_plus_jacobian(x, plus.data());
    Eigen::Map<Eigen::Matrix<double, kSe3TangentSize, kSe3BlockSize, Eigen::RowMajor>> J(jacobian);
    J = plus.transpose();
    J.bottomRows<3>() *= 0.5;
    return true;
  }
};

struct State {
  std::vector<std::array<double, 3>> p2;  // 2D: x, y, theta
  std::vector<std::array<double, 3>> t3;  // 3D translation
  std::vector<std::array<double, 4>> q3;  // 3D quaternion, Eigen order x y z w
};

State to_state(const PoseGraph& g) {
  State s;
  for (const PoseGraph::Vertex& v : g.vertices) {
    const Eigen::Vector3d t = v.T_world_vertex.translation();
    if (g.kind == PoseGraph::Kind::kSE2) {
      const Eigen::Matrix3d r = v.T_world_vertex.linear();
      s.p2.push_back({t.x(), t.y(), std::atan2(r(1, 0), r(0, 0))});
    } else {
      const Eigen::Quaterniond q = Eigen::Quaterniond(v.T_world_vertex.linear()).normalized();
      s.t3.push_back({t.x(), t.y(), t.z()});
      s.q3.push_back({q.x(), q.y(), q.z(), q.w()});
    }
  }
  return s;
}

void from_state(const State& s, PoseGraph& g) {
  for (std::size_t k = 0; k < g.vertices.size(); ++k) {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    if (g.kind == PoseGraph::Kind::kSE2) {
      T.linear() = Eigen::AngleAxisd(s.p2[k][2], Eigen::Vector3d::UnitZ()).toRotationMatrix();
      T.translation() = Eigen::Vector3d(s.p2[k][0], s.p2[k][1], 0.0);
    } else {
      const Eigen::Quaterniond q(s.q3[k][3], s.q3[k][0], s.q3[k][1], s.q3[k][2]);
      T.linear() = q.normalized().toRotationMatrix();
      T.translation() = Eigen::Vector3d(s.t3[k][0], s.t3[k][1], s.t3[k][2]);
    }
    g.vertices[k].T_world_vertex = T;
    g.vertices[k].has_estimate = true;
  }
}

ceres::Solver::Options solver_options(const OptimizerOptions& options, bool se_sync) {
  ceres::Solver::Options so;
  so.minimizer_type = ceres::TRUST_REGION;
  so.trust_region_strategy_type = ceres::LEVENBERG_MARQUARDT;
  so.linear_solver_type = ceres::SPARSE_NORMAL_CHOLESKY;
  so.max_num_iterations = options.max_iterations;
  so.function_tolerance = se_sync ? options.se_sync_function_tolerance : options.function_tolerance;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  return so;
}

ceres::Solver::Summary solve_stage(const PoseGraph& g, State& s, const OptimizerOptions& options, bool se_sync) {
  std::unordered_map<int, int> index;
  for (std::size_t k = 0; k < g.vertices.size(); ++k) index[g.vertices[k].id] = static_cast<int>(k);
  ceres::Problem problem;
  const bool planar = g.kind == PoseGraph::Kind::kSE2;
  for (const PoseGraph::Edge& e : g.edges) {
    const auto i = static_cast<std::size_t>(index.at(e.from));
    const auto j = static_cast<std::size_t>(index.at(e.to));
    ceres::LossFunction* loss = nullptr;
    if (!se_sync && options.robust_loss && std::abs(e.to - e.from) != 1) loss = new ceres::HuberLoss(options.huber_delta);
    if (planar) {
      ceres::CostFunction* cost = nullptr;
      if (se_sync) {
        cost = new ceres::AutoDiffCostFunction<SeSyncSe2Error, 4, 3, 3>(
            new SeSyncSe2Error(e.T_from_to, se_sync_weights(g.kind, e.information)));
      } else {
        const Eigen::Matrix3d r = e.T_from_to.linear();
        cost = new ceres::AutoDiffCostFunction<G2oSe2Error, 3, 3, 3>(new G2oSe2Error(
            e.T_from_to.translation().x(), e.T_from_to.translation().y(), std::atan2(r(1, 0), r(0, 0)),
            Eigen::Matrix3d(whitening(e.information))));
      }
      problem.AddResidualBlock(cost, loss, s.p2[i].data(), s.p2[j].data());
    } else {
      ceres::CostFunction* cost = nullptr;
      if (se_sync) {
        cost = new ceres::AutoDiffCostFunction<SeSyncSe3Error, 12, 3, 4, 3, 4>(
            new SeSyncSe3Error(e.T_from_to, se_sync_weights(g.kind, e.information)));
      } else {
        cost = new ceres::AutoDiffCostFunction<G2oSe3Error, 6, 3, 4, 3, 4>(
            new G2oSe3Error(e.T_from_to, Eigen::Matrix<double, 6, 6>(whitening(e.information))));
      }
      problem.AddResidualBlock(cost, loss, s.t3[i].data(), s.q3[i].data(), s.t3[j].data(), s.q3[j].data());
    }
  }
  if (!planar) {
    for (std::size_t k = 0; k < g.vertices.size(); ++k) {
      if (problem.HasParameterBlock(s.q3[k].data())) {
        problem.SetManifold(s.q3[k].data(), new ceres::EigenQuaternionManifold);
      }
    }
  }
  for (int a : anchor_indices(g)) {
    const auto ua = static_cast<std::size_t>(a);
    if (planar) {
      if (problem.HasParameterBlock(s.p2[ua].data())) problem.SetParameterBlockConstant(s.p2[ua].data());
    } else if (problem.HasParameterBlock(s.t3[ua].data())) {
      problem.SetParameterBlockConstant(s.t3[ua].data());
      problem.SetParameterBlockConstant(s.q3[ua].data());
    }
  }
  ceres::Solver::Summary summary;
  if (problem.NumResidualBlocks() > 0) ceres::Solve(solver_options(options, se_sync), &problem, &summary);
  return summary;
}

// Near the optimum the Gauss-Newton model leaves out the curvature of SO(3) and can be much steeper
// than f along the step: on sphere2500 a step gains ~1.85x the decrease the model predicts, i.e. it is
// ~1/7 of the minimiser along its line, and LM crawls (17 steps). With rho = actual / predicted
// decrease, the quadratic through f(0), f'(0) (the model's) and f(1) has its minimum at
// alpha = 1 / (2 - rho). Plain LM runs until a step shows rho > kStretchRho; from then on one LM step
// per Ceres call, each stretched to that alpha (at most 10) and kept where f is lower. Each call
// repeats Ceres' set-up (~20 ms of CPU on parking-garage), so graphs whose model stays good
// (parking-garage, rho ~ 1) keep the plain loop. sphere2500: 10 steps instead of 17, 35 % less CPU.
constexpr double kStretchRho = 1.3;

class StopWhenModelTooSteep final : public ceres::IterationCallback {
 public:
  ceres::CallbackReturnType operator()(const ceres::IterationSummary& it) override {
    if (it.iteration > 0 && it.step_is_successful && it.relative_decrease > kStretchRho) {
      return ceres::SOLVER_TERMINATE_SUCCESSFULLY;
    }
    return ceres::SOLVER_CONTINUE;
  }
};

struct ExtrapolatedSummary {
  int steps = 0;
  bool converged = false;
  std::string message;
};

ExtrapolatedSummary solve_with_extrapolation(ceres::Problem& problem, std::vector<Se3Block>& blocks,
                                             const OptimizerOptions& options) {
  ExtrapolatedSummary out;
  if (problem.NumResidualBlocks() == 0) return out;
  ceres::Solver::Options so = solver_options(options, true);
  StopWhenModelTooSteep stop;
  so.callbacks.push_back(&stop);
  {
    ceres::Solver::Summary plain;
    ceres::Solve(so, &problem, &plain);
    out.steps = std::max(0, static_cast<int>(plain.iterations.size()) - 1);
    out.message = plain.message;
    out.converged = plain.termination_type == ceres::CONVERGENCE;
    if (plain.termination_type != ceres::USER_SUCCESS || out.steps >= options.max_iterations) return out;
    so.initial_trust_region_radius = plain.iterations.back().trust_region_radius;
  }
  so.callbacks.clear();
  so.max_num_iterations = 1;
  const Se3BlockManifold manifold;
  std::vector<Se3Block> before, gauss_newton;
  char buf[160];
  while (out.steps < options.max_iterations) {
    before = blocks;
    ceres::Solver::Summary summary;
    ceres::Solve(so, &problem, &summary);
    ++out.steps;
    if (summary.termination_type == ceres::CONVERGENCE || summary.iterations.size() < 2) {
      out.converged = summary.termination_type == ceres::CONVERGENCE;
      out.message = summary.message;
      return out;
    }
    if (summary.termination_type == ceres::FAILURE || summary.termination_type == ceres::USER_FAILURE) {
      out.message = summary.message;
      return out;
    }
    const ceres::IterationSummary& it = summary.iterations.back();
    so.initial_trust_region_radius = it.trust_region_radius;  // carry LM's damping over
    if (!it.step_is_successful) continue;                      // Ceres shrank the region; retry
    double cost = summary.final_cost;
    const double alpha = std::min(1.0 / std::max(2.0 - it.relative_decrease, 0.1), 10.0);
    if (alpha > 1.05) {
      gauss_newton = blocks;
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        double delta[kSe3TangentSize];
        manifold.Minus(gauss_newton[k].data(), before[k].data(), delta);
        for (double& d : delta) d *= alpha;
        manifold.Plus(before[k].data(), delta, blocks[k].data());
      }
      double stretched = 0.0;
      problem.Evaluate(ceres::Problem::EvaluateOptions(), &stretched, nullptr, nullptr, nullptr);
      if (std::isfinite(stretched) && stretched < cost) {
        cost = stretched;
      } else {
        blocks = gauss_newton;
      }
    }
    if (summary.initial_cost - cost < options.se_sync_function_tolerance * summary.initial_cost) {
      std::snprintf(buf, sizeof buf, "Function tolerance reached after %d steps: |cost_change|/cost %.3e <= %.3e",
                    out.steps, (summary.initial_cost - cost) / summary.initial_cost, options.se_sync_function_tolerance);
      out.converged = true;
      out.message = buf;
      return out;
    }
  }
  std::snprintf(buf, sizeof buf, "Maximum number of steps reached (%d)", out.steps);
  out.message = buf;
  return out;
}

// Stage 2 on SE(3) with closed-form Jacobians: one [t, R] block per pose (index as in g.vertices).
ExtrapolatedSummary solve_se_sync_se3_analytic(const PoseGraph& g, std::vector<Se3Block>& blocks,
                                                  const OptimizerOptions& options) {
  std::unordered_map<int, int> index;
  for (std::size_t k = 0; k < g.vertices.size(); ++k) index[g.vertices[k].id] = static_cast<int>(k);
  ceres::Problem::Options po;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;  // one manifold shared by every block
  ceres::Problem problem(po);
  Se3BlockManifold manifold;
  for (const PoseGraph::Edge& e : g.edges) {
    const auto i = static_cast<std::size_t>(index.at(e.from));
    const auto j = static_cast<std::size_t>(index.at(e.to));
    problem.AddResidualBlock(new SeSyncSe3Analytic(e.T_from_to, se_sync_weights(g.kind, e.information)), nullptr,
                             blocks[i].data(), blocks[j].data());
  }
  for (Se3Block& b : blocks) {
    if (problem.HasParameterBlock(b.data())) problem.SetManifold(b.data(), &manifold);
  }
  for (int a : anchor_indices(g)) {
    double* b = blocks[static_cast<std::size_t>(a)].data();
    if (problem.HasParameterBlock(b)) problem.SetParameterBlockConstant(b);
  }
  return solve_with_extrapolation(problem, blocks, options);
}

double elapsed_ms(std::chrono::steady_clock::time_point since) {
  return std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - since).count();
}

}  // namespace

OptimizationResult optimize(const PoseGraph& graph, const OptimizerOptions& options) {
  if (auto err = options.Validate()) {
    throw std::invalid_argument("OptimizerOptions." + err->field + " " + err->rule);
  }
  check_pose_graph(graph);
  OptimizationResult result;
  const auto t0 = std::chrono::steady_clock::now();
  switch (options.init) {
    case OptimizerOptions::Init::kAsGiven: result.graph = initialize_spanning_tree(graph, true); break;
    case OptimizerOptions::Init::kSpanningTree: result.graph = initialize_spanning_tree(graph, false); break;
    case OptimizerOptions::Init::kChordal: result.graph = initialize_chordal(graph); break;
  }
  result.init_time_ms = elapsed_ms(t0);
  result.initial_se_sync = se_sync_objective(result.graph);

  const auto t1 = std::chrono::steady_clock::now();
  State state = to_state(result.graph);
  result.stage1_se_sync = result.initial_se_sync;
  if (options.runs_chi2_stage()) {
    const ceres::Solver::Summary s1 = solve_stage(result.graph, state, options, false);
    result.chi2_stage_ran = true;
    result.initial_cost = s1.initial_cost;
    result.final_cost = s1.final_cost;
    result.iterations = static_cast<int>(s1.iterations.size());
    result.converged = s1.termination_type == ceres::CONVERGENCE;
    result.message = "chi2 stage: " + s1.message;
    from_state(state, result.graph);
    result.stage1_se_sync = se_sync_objective(result.graph);
  }
  result.chi2_time_ms = elapsed_ms(t1);
  if (options.refine_se_sync) {
    std::string message;
    if (result.graph.kind == PoseGraph::Kind::kSE3 && options.analytic_jacobians) {
      std::vector<Se3Block> blocks;
      blocks.reserve(result.graph.vertices.size());
      for (const PoseGraph::Vertex& v : result.graph.vertices) blocks.push_back(se3_block(v.T_world_vertex));
      const ExtrapolatedSummary s2 = solve_se_sync_se3_analytic(result.graph, blocks, options);
      for (std::size_t k = 0; k < blocks.size(); ++k) {
        result.graph.vertices[k].T_world_vertex = se3_from_block(blocks[k].data());
        result.graph.vertices[k].has_estimate = true;
      }
      result.iterations += s2.steps;
      result.converged = s2.converged;
      message = s2.message;
    } else {
      const ceres::Solver::Summary s2 = solve_stage(result.graph, state, options, true);
      from_state(state, result.graph);
      result.iterations += static_cast<int>(s2.iterations.size());
      result.converged = s2.termination_type == ceres::CONVERGENCE;
      message = s2.message;
    }
    result.message += std::string(result.message.empty() ? "" : "; ") + "SE-Sync stage: " + message;
  }
  result.time_ms = elapsed_ms(t1);
  result.final_se_sync = se_sync_objective(result.graph);
  return result;
}

}  // namespace semmap::pose_graph
