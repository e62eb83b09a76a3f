#include "semmap/shelves/shelf_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/core/format.hpp"
#include "semmap/shelves/band_cells.hpp"
#include "semmap/shelves/disjoint_sets.hpp"
#include "semmap/shelves/face_evidence.hpp"
#include "semmap/shelves/pole_directions.hpp"

namespace semmap::shelves {
namespace {


double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

Eigen::Vector2d along(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }
Eigen::Vector2d across(double yaw) { return {-std::sin(yaw), std::cos(yaw)}; }

struct Row {
  double v_m = 0.0;
  std::vector<double> u_m;  // sorted
  std::vector<Eigen::Vector2d> poles_m;  // the same poles, in the same order
};

// Poles grouped by their offset across the rack: a gap of more than row_gap_m starts a new row.
std::vector<Row> rows_of(const std::vector<Eigen::Vector2d>& poles, const Eigen::Vector2d& origin, double yaw, double row_gap_m) {
  struct Placed {
    double v, u;
    Eigen::Vector2d p;
  };
  std::vector<Placed> placed;
  for (const auto& p : poles) placed.push_back({(p - origin).dot(across(yaw)), (p - origin).dot(along(yaw)), p});
  std::sort(placed.begin(), placed.end(), [](const Placed& a, const Placed& b) { return a.v != b.v ? a.v < b.v : a.u < b.u; });
  std::vector<Row> rows;
  for (std::size_t k = 0; k < placed.size(); ++k) {
    if (k == 0 || placed[k].v - placed[k - 1].v > row_gap_m) rows.push_back({});
    rows.back().u_m.push_back(placed[k].u);
    rows.back().poles_m.push_back(placed[k].p);
    rows.back().v_m += placed[k].v;
  }
  for (auto& row : rows) {
    row.v_m /= static_cast<double>(row.u_m.size());
    std::vector<std::size_t> order(row.u_m.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return row.u_m[a] < row.u_m[b]; });
    Row sorted{row.v_m, {}, {}};
    for (std::size_t i : order) {
      sorted.u_m.push_back(row.u_m[i]);
      sorted.poles_m.push_back(row.poles_m[i]);
    }
    row = std::move(sorted);
  }
  return rows;
}

struct Segment {
  std::vector<Eigen::Vector2d> poles_m;
  double yaw_rad = 0.0;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // the rack frame: u along yaw, v to the left
};

double max_rack_depth(const ShelfOptions& o) { return 2 * o.pallet_depth_m + 0.8; }

// An outer row of one pole is no row of the rack: a rack's rows have an upright at every frame,
// while a person or a pallet standing off the rack's end, within the links across, adds a lone
// pole that made a single rack double and put its slots in the aisle (tuning world open/10).
// Such poles go to `dropped`, outermost first, while more than one row is left, and only when
// the rest is still a rack (min_rack_poles): a short piece of a rack may show one pole per row.
void drop_lone_outer_rows(Segment& s, double row_gap_m, int min_rack_poles, std::vector<Eigen::Vector2d>& dropped) {
  const std::vector<Row> rows = rows_of(s.poles_m, s.origin_m, s.yaw_rad, row_gap_m);
  std::size_t front = 0, back = rows.size();
  const auto lone = [&](std::size_t r) { return rows[r].poles_m.size() < 2; };
  while (back - front > 1 && lone(front)) ++front;
  while (back - front > 1 && lone(back - 1)) --back;
  if (front == 0 && back == rows.size()) return;
  std::size_t kept = 0;
  for (std::size_t r = front; r < back; ++r) kept += rows[r].poles_m.size();
  if (static_cast<int>(kept) < min_rack_poles) return;
  s.poles_m.clear();
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::vector<Eigen::Vector2d>& to = r >= front && r < back ? s.poles_m : dropped;
    to.insert(to.end(), rows[r].poles_m.begin(), rows[r].poles_m.end());
  }
}

// The share of the lattice's bays along which the band's top view is unbroken, between the
// uprights, along the front or the back row: the load beams (and the goods on them) that every
// rack has. One row suffices, since a wall or goods may hide the other from the sensor.
double unbroken_bay_share(const BandCells& band_cells, const Segment& s, const BayLattice& lat, const std::vector<Row>& rows,
                          const ShelfOptions& o) {
  if (lat.bays() <= 0) return 0.0;
  int unbroken = 0;
  for (int bay = 0; bay < lat.bays(); ++bay) {
    for (const Row* row : {&rows.front(), &rows.back()}) {
      const Eigen::Vector2d on_row = s.origin_m + across(s.yaw_rad) * row->v_m;
      const Eigen::Vector2d a = on_row + along(s.yaw_rad) * (lat.u(bay) + o.pole_width_m / 2);
      const Eigen::Vector2d b = on_row + along(s.yaw_rad) * (lat.u(bay + 1) - o.pole_width_m / 2);
      if (band_cells.continuous(a, b, o.row_gap_m / 2, 0.0)) {
        ++unbroken;
        break;
      }
    }
  }
  return static_cast<double>(unbroken) / lat.bays();
}

// A pole group deeper than a double rack is racks chained across aisles by stray poles (clutter,
// people, goods edges in the aisle): its rows, weakest first, are dropped until the rest falls
// apart at gaps a rack's rows never have (1.5 pallet depths) into pieces no deeper than a rack.
std::vector<Segment> split_too_deep(Segment s, const ShelfOptions& o, std::vector<Eigen::Vector2d>& dropped) {
  struct PoleRow {
    double v = 0;
    std::vector<Eigen::Vector2d> poles;
  };
  std::vector<std::pair<double, Eigen::Vector2d>> by_v;
  for (const auto& p : s.poles_m) by_v.push_back({(p - s.origin_m).dot(across(s.yaw_rad)), p});
  std::sort(by_v.begin(), by_v.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  std::vector<PoleRow> rows;
  for (std::size_t k = 0; k < by_v.size(); ++k) {
    if (k == 0 || by_v[k].first - by_v[k - 1].first > o.row_gap_m) rows.push_back({0.0, {}});
    rows.back().poles.push_back(by_v[k].second);
    rows.back().v += by_v[k].first;
  }
  for (PoleRow& r : rows) r.v /= static_cast<double>(r.poles.size());  // the mean, as the rack's rows are measured
  const double gap_m = 1.5 * o.pallet_depth_m;
  std::vector<Segment> pieces;
  std::vector<std::vector<PoleRow>> pending = {rows};
  while (!pending.empty()) {
    std::vector<PoleRow> group = std::move(pending.back());
    pending.pop_back();
    if (group.empty()) continue;
    const double depth = group.back().v - group.front().v + o.pole_width_m;
    std::size_t count = 0;
    for (const PoleRow& r : group) count += r.poles.size();
    if (depth <= max_rack_depth(o) || group.size() == 1) {
      Segment piece{{}, s.yaw_rad, s.origin_m};
      for (const PoleRow& r : group) piece.poles_m.insert(piece.poles_m.end(), r.poles.begin(), r.poles.end());
      if (static_cast<int>(count) >= o.min_rack_poles) pieces.push_back(std::move(piece));
      else dropped.insert(dropped.end(), piece.poles_m.begin(), piece.poles_m.end());
      continue;
    }
    const auto weakest = std::min_element(group.begin(), group.end(),
                                          [](const PoleRow& a, const PoleRow& b) { return a.poles.size() < b.poles.size(); });
    dropped.insert(dropped.end(), weakest->poles.begin(), weakest->poles.end());
    group.erase(weakest);
    std::vector<PoleRow> chunk;
    for (std::size_t k = 0; k < group.size(); ++k) {
      if (k > 0 && group[k].v - group[k - 1].v >= gap_m) {
        pending.push_back(std::move(chunk));
        chunk.clear();
      }
      chunk.push_back(std::move(group[k]));
    }
    pending.push_back(std::move(chunk));
  }
  return pieces;
}

// Goods edges at the gaps between the pallets of one bay stand like poles between two frames, and
// pallets stand at the same places on every beam level, so those edges span the rack's height
// like frames do. A half or a third of the spacing then fits every pole, and wins. But goods hide
// frames at random, so on a true lattice every residue class of its points (every other point, or
// every third) holds about as many poles as the others; when one class holds the most and every
// other class under kShortBayPoleRatio of its poles, the bays are that many times as long and the
// others are goods edges (tuning world narrow/2: 0.19-0.50 where the true bays were twice as long,
// 0.87-0.96 where they were not). nullopt: keep the lattice.
constexpr double kShortBayPoleRatio = 0.6;
// Fewer poles in the strongest class prove nothing: goods hide 4 of 6 poles unevenly by chance
// (a 20 s map of coop_like had a rack of 2 m bays with 6 poles taken for 4 m bays).
constexpr std::size_t kShortBayMinPoles = 8;
std::optional<BayLattice> without_short_bays(const std::vector<double>& u, const BayLattice& lattice,
                                             const BayLatticeOptions& o) {
  for (int multiple : {2, 3}) {
    const double longer_m = multiple * lattice.spacing_m;
    if (longer_m > o.max_spacing_m) continue;
    std::vector<std::size_t> count(static_cast<std::size_t>(multiple), 0);
    for (std::size_t i = 0; i < u.size(); ++i) {
      if (!lattice.on_lattice[i]) continue;
      const long k = std::lround((u[i] - lattice.phase_m) / lattice.spacing_m);
      ++count[static_cast<std::size_t>(((k % multiple) + multiple) % multiple)];
    }
    const auto majority = static_cast<int>(std::max_element(count.begin(), count.end()) - count.begin());
    bool others_few = count[static_cast<std::size_t>(majority)] >= kShortBayMinPoles;
    for (int c = 0; c < multiple; ++c) {
      if (c != majority && !(static_cast<double>(count[static_cast<std::size_t>(c)]) <
                             kShortBayPoleRatio * static_cast<double>(count[static_cast<std::size_t>(majority)]))) {
        others_few = false;
      }
    }
    if (!others_few) continue;
    std::optional<BayLattice> longer = fit_bay_lattice(u, o, longer_m);
    if (!longer) continue;
    // The longer lattice must stand on the majority's poles, not on the goods edges.
    const double majority_phase_m = lattice.phase_m + majority * lattice.spacing_m;
    if (std::abs(std::remainder(longer->phase_m - majority_phase_m, longer->spacing_m)) > o.tolerance_m) continue;
    return longer;
  }
  return std::nullopt;
}

// The goods edges of bays holding two pallets can also put a lattice at 2/3 of the bay (or 3/5,
// ...) that holds every other frame and the edges: a lattice at p/q of the spacing (p > q, in
// lowest terms) holds only 1/p of a true lattice's poles, but nearly all of the frames when the
// lattice found was the fraction. So when one at 3/2, 5/3, 4/3, 5/2 or 5/4 of the spacing holds
// at least kLongerBayShare of the poles on it, the bays are that long (tuning world mixed/2: a
// rack of 2.49 m bays fitted at 1.66 m, 29 poles on it, 26 of them on the 2.49 m lattice).
constexpr double kLongerBayShare = 0.8;
std::optional<BayLattice> without_fractional_bays(const std::vector<double>& u, const BayLattice& lattice,
                                                  const BayLatticeOptions& o) {
  if (lattice.poles_on < kShortBayMinPoles) return std::nullopt;
  std::optional<BayLattice> best;
  for (double ratio : {3.0 / 2.0, 5.0 / 3.0, 4.0 / 3.0, 5.0 / 2.0, 5.0 / 4.0}) {
    const double longer_m = ratio * lattice.spacing_m;
    if (longer_m > o.max_spacing_m) continue;
    std::optional<BayLattice> longer = fit_bay_lattice(u, o, longer_m);
    if (!longer || static_cast<double>(longer->poles_on) < kLongerBayShare * static_cast<double>(lattice.poles_on)) continue;
    if (!best || longer->poles_on > best->poles_on) best = longer;
  }
  return best;
}

struct RackCandidate {
  Segment segment;     // every pole of the group; lattice.on_lattice says which are the rack's
  BayLattice lattice;
};

struct RackGrouping {
  std::vector<RackCandidate> racks;
  std::vector<Eigen::Vector2d> other_poles_m;
  std::vector<std::string> notes;
  double link_along_m = 0.0;
  std::size_t poles_on = 0;  // poles on the racks' lattices: how well this axis explains the poles
};

// Steps 2 and 3 for one choice of the racks' long axis (one of the two dominant directions).
RackGrouping group_racks(const std::vector<Pole>& poles, double axis_yaw, const BandCells& band_cells,
                         const BayLatticeOptions& lattice_options, const ShelfOptions& options) {
  RackGrouping grouping;
  double link_along_m = 0.0;
  if (options.aisle_width_m) {
    link_along_m = *options.aisle_width_m;
  } else {
    // Without w_a: three and a half times the common gap between neighbours in a row (two hidden
    // poles in a row still link).
    std::vector<double> gaps;
    for (std::size_t i = 0; i < poles.size(); ++i) {
      double nearest = INFINITY;
      for (std::size_t j = 0; j < poles.size(); ++j) {
        const Eigen::Vector2d d = poles[j].xy_m - poles[i].xy_m;
        const double du = std::abs(d.dot(along(axis_yaw))), dv = std::abs(d.dot(across(axis_yaw)));
        if (j != i && dv < options.row_gap_m && du >= options.lattice.min_spacing_m) nearest = std::min(nearest, du);
      }
      if (nearest <= options.lattice.max_spacing_m) gaps.push_back(nearest);
    }
    link_along_m = 3.5 * (gaps.empty() ? options.lattice.max_spacing_m : median(gaps));
  }
  grouping.link_along_m = link_along_m;
  const double across_link_m = 1.5 * options.pallet_depth_m;
  // Further along one row, poles link while the rack's structure (beams, goods) runs on between
  // them without a break: goods hide several poles in a row, but an aisle across the rack is
  // empty in the band.
  DisjointSets pole_sets(poles.size());
  for (std::size_t i = 0; i < poles.size(); ++i) {
    for (std::size_t j = i + 1; j < poles.size(); ++j) {
      const Eigen::Vector2d d = poles[j].xy_m - poles[i].xy_m;
      const double du = std::abs(d.dot(along(axis_yaw))), dv = std::abs(d.dot(across(axis_yaw)));
      if (du < link_along_m && dv < across_link_m) pole_sets.join(i, j);
      else if (du < options.max_bridge_m && dv < options.row_gap_m &&
               band_cells.continuous(poles[i].xy_m, poles[j].xy_m, options.row_gap_m / 2, options.max_structure_gap_m)) {
        pole_sets.join(i, j);
      }
    }
  }
  std::vector<std::vector<std::size_t>> members(poles.size());
  for (std::size_t i = 0; i < poles.size(); ++i) members[pole_sets.find(i)].push_back(i);
  std::vector<Segment> segments;
  for (const auto& m : members) {
    if (m.empty()) continue;
    if (static_cast<int>(m.size()) < options.min_rack_poles) {
      for (std::size_t i : m) grouping.other_poles_m.push_back(poles[i].xy_m);
      continue;
    }
    Segment s;
    for (std::size_t i : m) s.poles_m.push_back(poles[i].xy_m);
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : s.poles_m) mean += p;
    mean /= static_cast<double>(s.poles_m.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : s.poles_m) cov += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov);
    const Eigen::Vector2d axis = solver.eigenvectors().col(1);
    s.yaw_rad = wrap_half_pi(std::atan2(axis.y(), axis.x()));
    // Orientation: racks within snap_angle_rad of the dominant direction (or its normal) take it.
    if (std::abs(wrap_half_pi(s.yaw_rad - axis_yaw)) <= options.snap_angle_rad) s.yaw_rad = axis_yaw;
    else if (std::abs(wrap_half_pi(s.yaw_rad - axis_yaw - M_PI / 2)) <= options.snap_angle_rad) {
      s.yaw_rad = wrap_half_pi(axis_yaw + M_PI / 2);
    }
    s.origin_m = mean;
    for (Segment& piece : split_too_deep(std::move(s), options, grouping.other_poles_m)) segments.push_back(std::move(piece));
  }

  for (Segment& s : segments) {
    std::vector<double> u;
    for (const auto& p : s.poles_m) u.push_back((p - s.origin_m).dot(along(s.yaw_rad)));
    std::optional<BayLattice> lattice = fit_bay_lattice(u, lattice_options, options.pole_spacing_m);
    if (lattice && !options.pole_spacing_m) {
      // Repeated: a sixth of the bays is half of a third.
      for (int n = 0; n < 2; ++n) {
        if (std::optional<BayLattice> longer = without_short_bays(u, *lattice, lattice_options)) lattice = longer;
      }
      if (std::optional<BayLattice> longer = without_fractional_bays(u, *lattice, lattice_options)) lattice = longer;
    }
    if (!lattice) {
      grouping.notes.push_back("a group of " + std::to_string(s.poles_m.size()) + " poles without a regular spacing dropped");
      for (const auto& p : s.poles_m) grouping.other_poles_m.push_back(p);
      continue;
    }
    if (static_cast<int>(lattice->poles_on) < options.min_rack_poles) {
      for (const auto& p : s.poles_m) grouping.other_poles_m.push_back(p);
      continue;
    }
    grouping.racks.push_back({std::move(s), *lattice});  // all its poles: the common spacing may refit them
  }
  // What the axis explains, counted over the racks that can stand. Not racks across the axis: they
  // were linked only by the short links across it (a pallet depth and a half), so goods edges chop
  // one long rack into pieces that each fit a lattice of their own and together put more poles
  // "on lattices" than the whole rack does (tuning worlds open/6, 8, 9: 15 pieces beat 3 racks
  // by 3 poles); racks that run that way are the other axis's to explain. And not pole groups
  // without load beams (step 4 drops them): block stacks line up along either axis.
  for (const RackCandidate& r : grouping.racks) {
    const bool across_axis = std::abs(wrap_half_pi(r.segment.yaw_rad - axis_yaw - M_PI / 2)) < 1e-9;
    if (across_axis) continue;
    std::vector<Eigen::Vector2d> on;
    for (std::size_t i = 0; i < r.segment.poles_m.size(); ++i) {
      if (r.lattice.on_lattice[i]) on.push_back(r.segment.poles_m[i]);
    }
    const std::vector<Row> rows = rows_of(on, r.segment.origin_m, r.segment.yaw_rad, options.row_gap_m);
    if (unbroken_bay_share(band_cells, r.segment, r.lattice, rows, options) < options.min_beam_share) continue;
    grouping.poles_on += r.lattice.poles_on;
  }
  return grouping;
}

}  // namespace

std::optional<OptionError> ShelfOptions::Validate() const {
  if (auto e = poles.Validate()) return e;
  if (auto e = require_non_negative("voxel_m", voxel_m)) return e;
  if (aisle_width_m && !(*aisle_width_m > 0)) {
    return OptionError{"aisle_width_m", "must be > 0 (got " + format_number(*aisle_width_m) + "); leave it out to estimate it"};
  }
  if (auto e = require_positive("pallet_along_m", pallet_along_m)) return e;
  if (auto e = require_positive("pallet_depth_m", pallet_depth_m)) return e;
  if (auto e = require_non_negative("pole_width_m", pole_width_m)) return e;
  if (pole_spacing_m && !(*pole_spacing_m > pallet_along_m + pole_width_m)) {
    return OptionError{"pole_spacing_m", "must hold at least one pallet between poles (got " + format_number(*pole_spacing_m) + ")"};
  }
  if (auto e = require_non_negative("min_pole_height_m", min_pole_height_m)) return e;
  if (auto e = require_non_negative("min_pallet_clearance_m", min_pallet_clearance_m)) return e;
  if (auto e = require_in_range("min_rack_poles", min_rack_poles, 2, 1000000)) return e;
  if (auto e = require_positive("row_gap_m", row_gap_m)) return e;
  if (auto e = require_in_range("max_inferred_end_bays", max_inferred_end_bays, 0, 100)) return e;
  if (auto e = require_non_negative("max_bridge_m", max_bridge_m)) return e;
  if (auto e = require_non_negative("max_structure_gap_m", max_structure_gap_m)) return e;
  if (auto e = require_non_negative("wall_clearance_m", wall_clearance_m)) return e;
  if (auto e = require_in_range("blocked_face_share", blocked_face_share, 0.0, 1.0)) return e;
  if (auto e = require_in_range("open_face_free_share", open_face_free_share, 0.0, 1.0)) return e;
  if (auto e = require_in_range("max_free_strip_m", max_free_strip_m, 0.5, 20.0)) return e;
  if (auto e = require_in_range("snap_angle_rad", snap_angle_rad, 0.0, M_PI / 4)) return e;
  if (auto e = require_in_range("min_beam_share", min_beam_share, 0.0, 1.0)) return e;
  if (!(lattice.min_spacing_m > 0 && lattice.min_spacing_m < lattice.max_spacing_m)) {
    return OptionError{"lattice.min_spacing_m", "must be > 0 and below lattice.max_spacing_m"};
  }
  if (auto e = require_positive("lattice.step_m", lattice.step_m)) return e;
  if (auto e = require_positive("lattice.tolerance_m", lattice.tolerance_m)) return e;
  if (auto e = require_in_range("lattice.empty_penalty", lattice.empty_penalty, 0.0, 10.0)) return e;
  return std::nullopt;
}

ShelfDetection detect_shelves(const PointCloud& map_cloud, const ShelfOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("shelves: " + e->field + ": " + e->rule);
  const auto start = std::chrono::steady_clock::now();
  ShelfDetection out;
  out.points_in = map_cloud.size();
  out.band_cell_m = options.poles.band_cell_m;
  PointCloud cloud;
  cloud.frame_id = map_cloud.frame_id;
  cloud.points.reserve(map_cloud.size());
  for (const auto& p : map_cloud.points) {
    if (p.allFinite()) cloud.points.push_back(p);
    else ++out.points_not_finite;
  }
  if (out.points_not_finite > 0) {
    out.notes.push_back(std::to_string(out.points_not_finite) + " points with NaN or infinite coordinates dropped");
  }
  if (options.voxel_m > 0) cloud = voxel_filter(cloud, options.voxel_m);
  const auto finish = [&] {
    out.time_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
    return out;
  };

  // 1. Poles.
  PoleDetection pd = detect_poles(cloud.points, options.poles);
  cloud = {};
  if (!pd.floor) {
    out.notes.push_back("no floor found (no near-level plane in the map): nothing to measure pole heights from");
    return finish();
  }
  out.points_in_band = pd.band.size();
  out.pole_points = pd.pole_points;
  out.band_cells_m = std::move(pd.band_cells_m);
  const std::vector<Eigen::Vector2f> floor_cells_m = std::move(pd.floor_cells_m);
  std::vector<Pole> poles;
  std::size_t short_poles = 0;
  for (const Pole& p : pd.poles) {
    if (p.top_m - p.bottom_m >= options.min_pole_height_m) poles.push_back(p);
    else {
      out.other_poles_m.push_back(p.xy_m);
      ++short_poles;
    }
  }
  out.poles = poles.size();
  if (short_poles > 0) {
    out.notes.push_back(std::to_string(short_poles) + " pole clusters shorter than " + format_number(options.min_pole_height_m) +
                        " m (goods edges, legs) not used");
  }
  if (poles.empty()) {
    out.notes.push_back("no poles found (" + std::to_string(out.pole_points) + " pole-shaped points, no cluster of " +
                        std::to_string(options.poles.min_pole_points) + " spanning " + format_number(options.min_pole_height_m) + " m)");
    return finish();
  }

  // 2. Racks: poles linked along the dominant direction up to w_a (goods hide poles, so
  //    neighbours along a rack can be several bays apart) and across it only up to a pallet depth
  //    and a half (the rows of one double rack), so that an aisle, always wider than that,
  //    separates racks even where it is narrower than w_a.
  //    The long axis is one of the two dominant directions (the pole pairs' mode and its normal):
  //    poles of racks aligned in a grid line up across the racks too, so both are tried and the
  //    one that puts more poles on rack lattices wins.
  // 3. Per rack (group_racks): the bay lattice of its poles; poles off it are not the rack's. A
  //    bay holds at least one pallet with the clearance racking standards ask for on each side
  //    (FEM 10.3.01: 75 mm); without that floor, the gaps between pallets side by side, which
  //    the pallets' edges outline like poles, would pass for bays a third as long.
  const double dominant_yaw = dominant_pole_direction(poles, options.lattice.max_spacing_m);
  const BandCells band_cells(out.band_cells_m, out.band_cell_m);
  BayLatticeOptions lattice_options = options.lattice;
  lattice_options.min_spacing_m = std::max(lattice_options.min_spacing_m,
                                           options.pallet_along_m + options.pole_width_m + 2 * options.min_pallet_clearance_m);
  RackGrouping grouping = group_racks(poles, dominant_yaw, band_cells, lattice_options, options);
  RackGrouping normal = group_racks(poles, wrap_half_pi(dominant_yaw + M_PI / 2), band_cells, lattice_options, options);
  if (normal.poles_on > grouping.poles_on) grouping = std::move(normal);
  out.aisle_width_m = grouping.link_along_m;
  out.other_poles_m.insert(out.other_poles_m.end(), grouping.other_poles_m.begin(), grouping.other_poles_m.end());
  out.notes.insert(out.notes.end(), grouping.notes.begin(), grouping.notes.end());
  std::vector<RackCandidate>& racks = grouping.racks;
  // Each rack keeps its own spacing (racks of one site differ); the site's most common one (the
  // median over the racks, each counted by its poles on the lattice) is reported, and is a prior
  // only for a rack with too few poles to tell its own (fewer than kShortBayMinPoles on its
  // lattice: a short run's map): it takes the common spacing when that explains half as many of
  // its poles. For every rack, the prior pulled racks of another spacing to the wrong one
  // (docs/methods/shelves.md).
  std::vector<double> spacings;
  for (const RackCandidate& r : racks) spacings.insert(spacings.end(), r.lattice.poles_on, r.lattice.spacing_m);
  out.pole_spacing_m = options.pole_spacing_m.value_or(median(spacings));
  if (!options.pole_spacing_m && out.pole_spacing_m > 0) {
    for (RackCandidate& r : racks) {
      if (r.lattice.poles_on >= kShortBayMinPoles ||
          std::abs(r.lattice.spacing_m - out.pole_spacing_m) < options.lattice.tolerance_m) {
        continue;
      }
      std::vector<double> u;
      for (const auto& p : r.segment.poles_m) u.push_back((p - r.segment.origin_m).dot(along(r.segment.yaw_rad)));
      const std::optional<BayLattice> common = fit_bay_lattice(u, lattice_options, out.pole_spacing_m);
      if (common && 2 * common->poles_on >= r.lattice.poles_on &&
          static_cast<int>(common->poles_on) >= options.min_rack_poles) {
        r.lattice = *common;
      }
    }
  }
  // From here on a rack's poles are those on its lattice.
  for (RackCandidate& r : racks) {
    std::vector<Eigen::Vector2d> on;
    for (std::size_t i = 0; i < r.segment.poles_m.size(); ++i) {
      (r.lattice.on_lattice[i] ? on : out.other_poles_m).push_back(r.segment.poles_m[i]);
    }
    r.segment.poles_m = std::move(on);
    const std::size_t before = r.segment.poles_m.size();
    drop_lone_outer_rows(r.segment, options.row_gap_m, options.min_rack_poles, out.other_poles_m);
    if (r.segment.poles_m.size() == before) continue;
    // The rack spans the bays of the poles left (a lone pole off its end had stretched it).
    BayLattice& lat = r.lattice;
    int first = INT32_MAX, last = INT32_MIN;
    for (const auto& p : r.segment.poles_m) {
      const int k = static_cast<int>(std::lround(((p - r.segment.origin_m).dot(along(r.segment.yaw_rad)) - lat.phase_m) / lat.spacing_m));
      first = std::min(first, k);
      last = std::max(last, k);
    }
    lat.phase_m = lat.u(first);
    lat.last = last - first;
    lat.first = 0;
    lat.on_lattice.assign(r.segment.poles_m.size(), true);
    lat.poles_on = r.segment.poles_m.size();
  }
  // Names in order of position, so that they stay put across runs on a similar map.
  std::sort(racks.begin(), racks.end(), [](const RackCandidate& a, const RackCandidate& b) {
    const Eigen::Vector2d ca = a.segment.origin_m, cb = b.segment.origin_m;
    return std::lround(ca.y()) != std::lround(cb.y()) ? ca.y() < cb.y() : ca.x() < cb.x();
  });

  // 4. Rows across, depth, accessible faces, bays and slots.
  const BandCells floor_cells(floor_cells_m, out.band_cell_m);
  const FaceEvidence evidence(band_cells, floor_cells, out.band_cell_m, options.wall_clearance_m,
                              std::min(out.aisle_width_m, options.max_free_strip_m));
  constexpr double kOutsideSeenShare = 0.2;
  const double max_depth = max_rack_depth(options);
  int rack_number = 0;
  for (const RackCandidate& r : racks) {
    const Segment& s = r.segment;
    BayLattice lat = r.lattice;
    const std::vector<Row> rows = rows_of(s.poles_m, s.origin_m, s.yaw_rad, options.row_gap_m);
    const double v_lo = rows.front().v_m, v_hi = rows.back().v_m;
    const double depth = v_hi - v_lo + options.pole_width_m;
    if (depth > max_depth) {
      out.notes.push_back("a pole group " + format_number(depth) + " m deep (more than two pallets) dropped");
      for (const auto& p : s.poles_m) out.other_poles_m.push_back(p);
      continue;
    }
    // End bays whose end poles goods hid: the lattice spans the poles seen, but where the rack's
    // structure (beams, goods) runs on for a whole bay along both outer rows, that bay is the
    // rack's too (an aisle across the lane is empty in the band).
    const auto structure_runs = [&](int k_from, int k_to) {
      for (const Row* row : {&rows.front(), &rows.back()}) {
        const Eigen::Vector2d a = s.origin_m + along(s.yaw_rad) * lat.u(k_from) + across(s.yaw_rad) * row->v_m;
        const Eigen::Vector2d b = s.origin_m + along(s.yaw_rad) * lat.u(k_to) + across(s.yaw_rad) * row->v_m;
        if (!band_cells.continuous(a, b, options.row_gap_m / 2, 0.0)) return false;  // all of the bay
      }
      return true;
    };
    for (int n = 0; n < options.max_inferred_end_bays && structure_runs(lat.last, lat.last + 1); ++n) ++lat.last;
    for (int n = 0; n < options.max_inferred_end_bays && structure_runs(lat.first, lat.first - 1); ++n) --lat.first;
    lat.phase_m = lat.u(lat.first);
    lat.last -= lat.first;
    lat.first = 0;
    const int per_bay = static_cast<int>(std::floor((lat.spacing_m - options.pole_width_m) / options.pallet_along_m + 1e-9));
    if (per_bay < 1) continue;
    const double beam_share = unbroken_bay_share(band_cells, s, lat, rows, options);
    if (beam_share < options.min_beam_share) {
      out.notes.push_back("a pole group of " + std::to_string(lat.bays()) + " bays at (" + format_number(s.origin_m.x()) +
                          ", " + format_number(s.origin_m.y()) + ") m with structure unbroken along " +
                          format_number(std::round(100 * beam_share)) + " % of them (no load beams: block stacks, people) dropped");
      for (const auto& p : s.poles_m) out.other_poles_m.push_back(p);
      continue;
    }
    const double u_lo = lat.u(lat.first), u_hi = lat.u(lat.last);
    RackDetection rack;
    char name[16];
    std::snprintf(name, sizeof(name), "R%02d", ++rack_number);
    rack.name = name;
    rack.yaw_rad = s.yaw_rad;
    rack.length_m = u_hi - u_lo + options.pole_width_m;
    rack.depth_m = depth;
    rack.double_sided = depth > options.pallet_depth_m + 0.6;
    rack.center_m = s.origin_m + along(s.yaw_rad) * (u_lo + u_hi) / 2 + across(s.yaw_rad) * (v_lo + v_hi) / 2;
    rack.poles_m = s.poles_m;
    rack.pole_spacing_m = lat.spacing_m;
    rack.bays = lat.bays();
    rack.beam_share = beam_share;
    // Faces: the outer rows. A single rack has one open face, the one without structure (a wall)
    // right behind it; a double rack's faces are both open unless something stands there. With
    // one row seen (the back hidden by goods or a wall), that row is the face, on either side.
    struct Face {
      double v_face;
      double sign;
      const char* side;
      double blocked;  // share of the face's length with structure right beyond it
      double free;     // share of the face's length with free floor seen an aisle wide beyond it
      double seen;     // share of the face's length with anything seen beyond it
    };
    std::vector<Face> faces;
    for (const auto& [row, sign, side] : {std::tuple{&rows.back(), +1.0, "left"}, {&rows.front(), -1.0, "right"}}) {
      const FaceLine line{s.origin_m, s.yaw_rad, row->v_m + sign * options.pole_width_m / 2, sign, u_lo, u_hi};
      faces.push_back({line.v_face_m, sign, side, evidence.blocked_share(line), evidence.free_share(line),
                       evidence.seen_share(line)});
    }
    std::vector<Face> open;
    // A double rack's faces are open unless structure stands right beyond them or nothing was seen
    // beyond (outside the building): an aisle the robot never drove shows little floor (a lidar
    // sees the floor from a few metres away only). A single rack has a back: its open face is the
    // one along which free floor was seen (behind it, the wall and the floor it hides are not).
    for (const Face& f : faces) {
      const bool reachable = rack.double_sided ? f.seen >= kOutsideSeenShare : f.free >= options.open_face_free_share;
      if (f.blocked < options.blocked_face_share && reachable) open.push_back(f);
    }
    // A single rack has one open face, and a rack is there to be reached: where the rule leaves
    // none (or both of a single rack), the face with more free floor seen along it is open, and on
    // a tie the one with less structure right beyond it (ghosts of a misaligned pass in the map).
    const auto more_open = [](const Face& a, const Face& b) {
      if (std::abs(a.free - b.free) > 0.1) return a.free > b.free;
      return a.blocked <= b.blocked;
    };
    const Face& freer = more_open(faces[0], faces[1]) ? faces[0] : faces[1];
    if ((!rack.double_sided && open.size() != 1) || open.empty()) {
      if (open.empty()) {
        out.notes.push_back("rack " + rack.name + ": no face with free floor along it and nothing right beyond; the " +
                            freer.side + " (" + format_number(std::round(100 * freer.free)) + " % free, " +
                            format_number(std::round(100 * freer.blocked)) + " % covered) taken as open");
      }
      open = {freer};
    }
    for (const Face& f : open) {
      rack.accessible_sides.push_back(f.side);
      const double v_slot = f.v_face - f.sign * options.pallet_depth_m / 2;
      for (int bay = 0; bay < lat.bays(); ++bay) {
        const double u0 = lat.u(bay) + options.pole_width_m / 2, u1 = lat.u(bay + 1) - options.pole_width_m / 2;
        for (int j = 0; j < per_bay; ++j) {
          const double uj = u0 + (u1 - u0) * (j + 0.5) / per_bay;
          const Eigen::Vector2d c = s.origin_m + along(s.yaw_rad) * uj + across(s.yaw_rad) * v_slot;
          PickSlot slot;
          char id[64];
          std::snprintf(id, sizeof(id), "%s-%s-%02d-%d", rack.name.c_str(), f.side, bay, j);
          slot.id = id;
          slot.rack = rack.name;
          slot.side = f.side;
          slot.bay = bay;
          slot.center_m = {c.x(), c.y(), pd.floor->floor_z_m(c.x(), c.y())};
          slot.yaw_rad = rack.yaw_rad;
          slot.along_m = options.pallet_along_m;
          slot.depth_m = options.pallet_depth_m;
          slot.score = 1.0;
          out.slots.push_back(slot);
        }
      }
    }
    out.racks.push_back(std::move(rack));
  }
  return finish();
}

}  // namespace semmap::shelves
