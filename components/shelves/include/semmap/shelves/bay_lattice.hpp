#pragma once
// The bays of one rack from the positions of its poles along the rack: rack poles stand on a
// regular lattice u_k = phase + k * spacing (one frame per bay), but a map shows only some of them
// (goods and other racks hide poles) and some pole-like things that are not on it (goods edges, a
// column or machine legs beside the rack). The lattice is the spacing and phase that put the most
// poles within tolerance of a lattice point, less a penalty per lattice point left empty between
// the outermost ones (half the spacing fits every pole too, but leaves every other point empty; a
// small spacing has a point near any pole-like thing). Spacing and phase are then refined by least
// squares over the poles on the lattice.

#include <optional>
#include <vector>

namespace semmap::shelves {

struct BayLatticeOptions {
  double min_spacing_m = 0.9;     // a pallet and a pole
  double max_spacing_m = 4.0;
  double step_m = 0.005;          // the spacing search's step (16 bays x 5 mm: within the tolerance)
  double tolerance_m = 0.07;      // a pole this near a lattice point is on it (pallet edges beside a gap are ~0.08 off)
  double empty_penalty = 0.2;     // per lattice point without a pole (goods hide most poles in full racks)
};

struct BayLattice {
  double spacing_m = 0.0;
  double phase_m = 0.0;           // u of lattice point 0
  int first = 0, last = 0;        // lattice indices of the outermost poles on it: bays first..last-1
  std::vector<bool> on_lattice;   // per input pole
  std::size_t poles_on = 0;
  double u(int k) const { return phase_m + k * spacing_m; }
  int bays() const { return last - first; }
};

// u_m: the poles' positions along the rack. fixed_spacing_m: the site's spacing when given (then
// only the phase is searched). Empty when fewer than two poles fit one lattice.
std::optional<BayLattice> fit_bay_lattice(const std::vector<double>& u_m, const BayLatticeOptions& options,
                                          std::optional<double> fixed_spacing_m = std::nullopt);

}  // namespace semmap::shelves
