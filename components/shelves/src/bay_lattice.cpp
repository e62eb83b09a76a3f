#include "semmap/shelves/bay_lattice.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>

#include <Eigen/Dense>

namespace semmap::shelves {
namespace {

struct Fit {
  double spacing = 0, phase = 0;
  double score = -INFINITY;
  std::size_t occupied = 0;
};

// The best phase for one spacing: each pole proposes itself as a lattice point. Score: the poles
// on the lattice (a frame seen in several rows counts each), less empty_penalty for each lattice
// point without one between the outermost (a small spacing puts a lattice point near anything,
// but leaves most of them empty).
// u_sorted: ascending, so that the lattice index k of the poles on it never decreases and the
// distinct lattice points are counted without a set (this runs ~600 spacings x n^2 per rack).
Fit best_phase(const std::vector<double>& u_sorted, double spacing, const BayLatticeOptions& o) {
  Fit best;
  best.spacing = spacing;
  for (double anchor : u_sorted) {
    std::size_t on = 0, occupied = 0;
    long first = 0, last = 0;
    for (double x : u_sorted) {
      const double k = std::round((x - anchor) / spacing);
      if (std::abs(x - anchor - k * spacing) > o.tolerance_m) continue;
      const auto ki = static_cast<long>(k);
      if (on == 0) first = ki;
      if (on == 0 || ki != last) ++occupied;
      last = ki;
      ++on;
    }
    const double span = static_cast<double>(last - first + 1);
    const double score = static_cast<double>(on) - o.empty_penalty * (span - static_cast<double>(occupied));
    if (score > best.score) {
      best.score = score;
      best.phase = anchor;
      best.occupied = occupied;
    }
  }
  return best;
}

}  // namespace

std::optional<BayLattice> fit_bay_lattice(const std::vector<double>& u, const BayLatticeOptions& o,
                                          std::optional<double> fixed_spacing_m) {
  if (u.size() < 2) return std::nullopt;
  std::vector<double> u_sorted = u;
  std::sort(u_sorted.begin(), u_sorted.end());
  std::vector<Fit> fits;
  if (fixed_spacing_m) {
    fits.push_back(best_phase(u_sorted, *fixed_spacing_m, o));
  } else {
    for (double s = o.min_spacing_m; s <= o.max_spacing_m + 1e-9; s += o.step_m) fits.push_back(best_phase(u_sorted, s, o));
  }
  // The best score; on a tie the larger spacing (a run of neighbouring steps ties within the
  // tolerance: least squares below settles the spacing).
  const Fit* chosen = nullptr;
  for (const Fit& f : fits) {
    if (f.occupied >= 2 && (!chosen || f.score >= chosen->score)) chosen = &f;
  }
  if (!chosen) return std::nullopt;
  // Refine: u_i = phase + k_i * spacing over the poles on the lattice (k_i fixed).
  double spacing = chosen->spacing, phase = chosen->phase;
  std::vector<int> k(u.size());
  std::vector<bool> on(u.size());
  for (int iteration = 0; iteration < 3; ++iteration) {
    std::size_t n = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      k[i] = static_cast<int>(std::lround((u[i] - phase) / spacing));
      on[i] = std::abs(u[i] - phase - k[i] * spacing) <= o.tolerance_m;
      n += on[i];
    }
    std::set<int> distinct;
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (on[i]) distinct.insert(k[i]);
    }
    if (distinct.size() < 2 || fixed_spacing_m) {  // one lattice point: the phase only
      double sum = 0;
      for (std::size_t i = 0; i < u.size(); ++i) {
        if (on[i]) sum += u[i] - k[i] * spacing;
      }
      phase = sum / static_cast<double>(n);
      continue;
    }
    Eigen::MatrixXd A(static_cast<Eigen::Index>(n), 2);
    Eigen::VectorXd b(static_cast<Eigen::Index>(n));
    Eigen::Index row = 0;
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (!on[i]) continue;
      A(row, 0) = 1.0;
      A(row, 1) = k[i];
      b(row++) = u[i];
    }
    const Eigen::Vector2d x = A.colPivHouseholderQr().solve(b);
    phase = x(0);
    spacing = x(1);
  }
  // Least squares may not leave the spacings searched (a fit dragged below the smallest bay).
  if (!fixed_spacing_m && (spacing < o.min_spacing_m - o.step_m || spacing > o.max_spacing_m + o.step_m)) return std::nullopt;
  BayLattice lattice;
  lattice.spacing_m = spacing;
  lattice.phase_m = phase;
  lattice.on_lattice.assign(u.size(), false);
  lattice.first = INT32_MAX;
  lattice.last = INT32_MIN;
  for (std::size_t i = 0; i < u.size(); ++i) {
    const int ki = static_cast<int>(std::lround((u[i] - phase) / spacing));
    if (std::abs(u[i] - phase - ki * spacing) > o.tolerance_m) continue;
    lattice.on_lattice[i] = true;
    ++lattice.poles_on;
    lattice.first = std::min(lattice.first, ki);
    lattice.last = std::max(lattice.last, ki);
  }
  if (lattice.poles_on < 2 || lattice.last == lattice.first) return std::nullopt;
  // Lattice index 0 at the first pole, so that bays number from 0 along the rack.
  lattice.phase_m = lattice.u(lattice.first);
  lattice.last -= lattice.first;
  lattice.first = 0;
  return lattice;
}

}  // namespace semmap::shelves
