#include "semmap/shelves/shelf_detector.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <numeric>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "semmap/core/cloud_filters.hpp"
#include "semmap/core/format.hpp"
#include "semmap/occupancy/ground_plane.hpp"
#include "semmap/shelves/radius_grid.hpp"

namespace semmap::shelves {
namespace {

// Union-find over indices, for the single-linkage clusterings.
class DisjointSets {
 public:
  explicit DisjointSets(std::size_t n) : parent_(n) { std::iota(parent_.begin(), parent_.end(), std::size_t{0}); }
  std::size_t find(std::size_t i) {
    while (parent_[i] != i) i = parent_[i] = parent_[parent_[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent_[find(a)] = find(b); }

 private:
  std::vector<std::size_t> parent_;
};

double wrap_half_pi(double yaw) {  // a line's direction: (-pi/2, pi/2]
  while (yaw > M_PI / 2) yaw -= M_PI;
  while (yaw <= -M_PI / 2) yaw += M_PI;
  return yaw;
}

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2), v.end());
  return v[v.size() / 2];
}

struct Pole {
  Eigen::Vector2d xy_m;
  std::size_t points;
};

struct Segment {
  std::vector<Eigen::Vector2d> poles_m;
  double yaw_rad = 0.0;
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();  // the rack frame: u along yaw, v to the left
};

Eigen::Vector2d along(double yaw) { return {std::cos(yaw), std::sin(yaw)}; }
Eigen::Vector2d across(double yaw) { return {-std::sin(yaw), std::cos(yaw)}; }

}  // namespace

std::optional<OptionError> ShelfOptions::Validate() const {
  if (auto e = shape.Validate()) return e;
  if (auto e = require_non_negative("voxel_m", voxel_m)) return e;
  if (!(h_min_m < h_max_m)) {
    return OptionError{"h_min_m", "must be below h_max_m (got " + format_number(h_min_m) + " and " + format_number(h_max_m) + ")"};
  }
  if (auto e = require_in_range("min_pole_points", min_pole_points, 1, 1000000)) return e;
  if (auto e = require_positive("aisle_width_m", aisle_width_m)) return e;
  if (auto e = require_positive("pallet_along_m", pallet_along_m)) return e;
  if (auto e = require_positive("pallet_depth_m", pallet_depth_m)) return e;
  if (auto e = require_non_negative("pole_width_m", pole_width_m)) return e;
  if (pole_spacing_m && !(*pole_spacing_m > pallet_along_m + pole_width_m)) {
    return OptionError{"pole_spacing_m", "must hold at least one pallet between poles (got " + format_number(*pole_spacing_m) + ")"};
  }
  if (auto e = require_in_range("min_rack_poles", min_rack_poles, 2, 1000000)) return e;
  if (auto e = require_positive("row_gap_m", row_gap_m)) return e;
  if (auto e = require_non_negative("wall_clearance_m", wall_clearance_m)) return e;
  if (auto e = require_in_range("snap_angle_rad", snap_angle_rad, 0.0, M_PI / 4)) return e;
  return std::nullopt;
}

ShelfDetection detect_shelves(const PointCloud& map_cloud, const ShelfOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("shelves: " + e->field + ": " + e->rule);
  const auto start = std::chrono::steady_clock::now();
  ShelfDetection out;
  out.points_in = map_cloud.size();
  PointCloud cloud;
  cloud.frame_id = map_cloud.frame_id;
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

  // 1. The floor, and the band above it where rack poles stand free of floor and ceiling.
  std::vector<Eigen::Vector3d> candidates;
  candidates.reserve(cloud.size());
  for (const auto& p : cloud.points) candidates.push_back(p.cast<double>());
  occupancy::GroundOptions ground;
  const auto floor = occupancy::estimate_floor(candidates, ground);
  if (!floor) {
    out.notes.push_back("no floor found (no near-level plane of " + std::to_string(ground.min_inliers) +
                        " points): nothing to measure pole heights from");
    return finish();
  }
  std::vector<Eigen::Vector3f> band;
  for (const auto& p : cloud.points) {
    const double h = floor->height_m(p.cast<double>());
    if (h > options.h_min_m && h < options.h_max_m) band.push_back(p);
  }
  out.points_in_band = band.size();

  // 2. Local shape per point, then pole points clustered at r; small clusters dropped.
  const std::vector<ShapeClass> classes = classify_shapes(band, options.shape);
  std::vector<Eigen::Vector3f> pole_points;
  for (std::size_t i = 0; i < band.size(); ++i) {
    if (classes[i] == ShapeClass::kPole) pole_points.push_back(band[i]);
  }
  out.pole_points = pole_points.size();
  const auto r = static_cast<float>(options.shape.radius_m);
  DisjointSets point_sets(pole_points.size());
  {
    const RadiusGrid grid(pole_points, r);
    std::vector<std::uint32_t> near;
    for (std::size_t i = 0; i < pole_points.size(); ++i) {
      grid.neighbours(pole_points[i], near);
      for (std::uint32_t j : near) point_sets.join(i, j);
    }
  }
  std::vector<Eigen::Vector2d> sums(pole_points.size(), Eigen::Vector2d::Zero());
  std::vector<std::size_t> counts(pole_points.size(), 0);
  for (std::size_t i = 0; i < pole_points.size(); ++i) {
    const std::size_t root = point_sets.find(i);
    sums[root] += pole_points[i].head<2>().cast<double>();
    ++counts[root];
  }
  std::vector<Pole> poles;
  for (std::size_t i = 0; i < pole_points.size(); ++i) {
    if (counts[i] >= static_cast<std::size_t>(options.min_pole_points)) poles.push_back({sums[i] / counts[i], counts[i]});
  }
  // One pole often comes out as several clusters stacked up (beams and goods cut its points);
  // clusters within two pole widths in x-y are one pole.
  {
    const double merge_m = std::max(0.2, 2 * options.pole_width_m);
    DisjointSets same(poles.size());
    for (std::size_t i = 0; i < poles.size(); ++i) {
      for (std::size_t j = i + 1; j < poles.size(); ++j) {
        if ((poles[i].xy_m - poles[j].xy_m).norm() < merge_m) same.join(i, j);
      }
    }
    std::vector<Pole> merged(poles.size(), Pole{Eigen::Vector2d::Zero(), 0});
    for (std::size_t i = 0; i < poles.size(); ++i) {
      Pole& m = merged[same.find(i)];
      m.xy_m += poles[i].xy_m * static_cast<double>(poles[i].points);
      m.points += poles[i].points;
    }
    poles.clear();
    for (Pole& m : merged) {
      if (m.points == 0) continue;
      m.xy_m /= static_cast<double>(m.points);
      poles.push_back(m);
    }
  }
  out.poles = poles.size();
  if (poles.empty()) {
    out.notes.push_back("no poles found (" + std::to_string(out.pole_points) + " pole-shaped points, no cluster of " +
                        std::to_string(options.min_pole_points) + ")");
    return finish();
  }

  // 3. Racks: poles linked along the racks' direction up to the aisle width w_a (goods hide poles,
  //    so neighbours along a rack can be several bays apart) and across it only up to a pallet
  //    depth and a half (the rows of one double rack), so that an aisle, always wider than that,
  //    separates racks even where it is narrower than w_a. The direction: the mode of the
  //    directions between nearby poles (1 degree bins, mod 180).
  std::vector<double> histogram(180, 0.0);
  for (std::size_t i = 0; i < poles.size(); ++i) {
    for (std::size_t j = i + 1; j < poles.size(); ++j) {
      const Eigen::Vector2d d = poles[j].xy_m - poles[i].xy_m;
      if (d.norm() > options.aisle_width_m || d.norm() < 0.3) continue;
      double a = std::atan2(d.y(), d.x()) * 180.0 / M_PI;
      if (a < 0) a += 180.0;
      histogram[static_cast<std::size_t>(a) % 180] += 1.0;
    }
  }
  std::size_t peak = 0;
  double best = -1;
  for (std::size_t b = 0; b < 180; ++b) {
    const double smoothed = histogram[(b + 179) % 180] + 2 * histogram[b] + histogram[(b + 1) % 180];
    if (smoothed > best) {
      best = smoothed;
      peak = b;
    }
  }
  const double dominant_yaw = wrap_half_pi((static_cast<double>(peak) + 0.5) * M_PI / 180.0);
  const double across_link_m = 1.5 * options.pallet_depth_m;
  DisjointSets pole_sets(poles.size());
  for (std::size_t i = 0; i < poles.size(); ++i) {
    for (std::size_t j = i + 1; j < poles.size(); ++j) {
      const Eigen::Vector2d d = poles[j].xy_m - poles[i].xy_m;
      const double du = std::abs(d.dot(along(dominant_yaw))), dv = std::abs(d.dot(across(dominant_yaw)));
      if (du < options.aisle_width_m && dv < across_link_m) pole_sets.join(i, j);
    }
  }
  std::vector<std::vector<std::size_t>> members(poles.size());
  for (std::size_t i = 0; i < poles.size(); ++i) members[pole_sets.find(i)].push_back(i);
  std::vector<Segment> segments;
  for (const auto& m : members) {
    if (m.empty()) continue;
    if (static_cast<int>(m.size()) < options.min_rack_poles) {
      for (std::size_t i : m) out.other_poles_m.push_back(poles[i].xy_m);
      continue;
    }
    Segment s;
    for (std::size_t i : m) s.poles_m.push_back(poles[i].xy_m);
    // The long axis by PCA of the pole positions.
    Eigen::Vector2d mean = Eigen::Vector2d::Zero();
    for (const auto& p : s.poles_m) mean += p;
    mean /= static_cast<double>(s.poles_m.size());
    Eigen::Matrix2d cov = Eigen::Matrix2d::Zero();
    for (const auto& p : s.poles_m) cov += (p - mean) * (p - mean).transpose();
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> solver(cov);
    const Eigen::Vector2d axis = solver.eigenvectors().col(1);
    s.yaw_rad = wrap_half_pi(std::atan2(axis.y(), axis.x()));
    s.origin_m = mean;
    segments.push_back(std::move(s));
  }

  // 4. Orientation: racks within snap_angle_rad of the warehouse's dominant direction take it (a
  //    rack's few poles, and one stray pole among them, give a noisier yaw than all the poles).
  for (Segment& seg : segments) {
    if (std::abs(wrap_half_pi(seg.yaw_rad - dominant_yaw)) <= options.snap_angle_rad) seg.yaw_rad = dominant_yaw;
    else if (std::abs(wrap_half_pi(seg.yaw_rad - dominant_yaw - M_PI / 2)) <= options.snap_angle_rad) {
      seg.yaw_rad = wrap_half_pi(dominant_yaw + M_PI / 2);
    }
  }

  // 5. The bay length: given, or the median gap between neighbouring poles of a row.
  struct Row {
    double v_m;
    std::vector<double> u_m;  // sorted
  };
  const auto rows_of = [&](const Segment& s) {
    std::vector<std::pair<double, double>> vu;
    for (const auto& p : s.poles_m) vu.push_back({(p - s.origin_m).dot(across(s.yaw_rad)), (p - s.origin_m).dot(along(s.yaw_rad))});
    std::sort(vu.begin(), vu.end());
    std::vector<Row> rows;
    for (std::size_t k = 0; k < vu.size(); ++k) {
      if (k == 0 || vu[k].first - vu[k - 1].first > options.row_gap_m) rows.push_back({0.0, {}});
      rows.back().u_m.push_back(vu[k].second);
      rows.back().v_m += vu[k].first;
    }
    for (auto& row : rows) {
      row.v_m /= static_cast<double>(row.u_m.size());
      std::sort(row.u_m.begin(), row.u_m.end());
    }
    return rows;
  };
  double spacing = options.pole_spacing_m.value_or(0.0);
  if (!options.pole_spacing_m) {
    std::vector<double> gaps;
    const double min_gap = options.pallet_along_m + options.pole_width_m;
    for (const auto& s : segments) {
      for (const Row& row : rows_of(s)) {
        for (std::size_t k = 1; k < row.u_m.size(); ++k) {
          const double g = row.u_m[k] - row.u_m[k - 1];
          if (g >= min_gap && g < 3 * options.aisle_width_m) gaps.push_back(g);
        }
      }
    }
    spacing = median(gaps);
    // Gaps of two or three bays (hidden poles) pull the median up when they are many: take the
    // median of the gaps near the smallest common one.
    std::vector<double> near;
    for (double g : gaps) {
      if (g < 1.5 * spacing) near.push_back(g);
    }
    if (!near.empty()) spacing = median(near);
    if (spacing <= 0) {
      out.notes.push_back("no two neighbouring poles a pallet apart: no bays to place slots in");
      return finish();
    }
  }
  out.pole_spacing_m = spacing;

  // 6. Per rack: rows across, depth, accessible faces, bays and slots.
  const auto points_beyond = [&](const Segment& s, double v_face, double sign, double u_lo, double u_hi) {
    std::size_t n = 0;
    for (const auto& p : band) {
      const Eigen::Vector2d d = p.head<2>().cast<double>() - s.origin_m;
      const double u = d.dot(along(s.yaw_rad)), v = d.dot(across(s.yaw_rad));
      const double beyond = (v - v_face) * sign;
      if (u > u_lo && u < u_hi && beyond > 0.25 && beyond < options.wall_clearance_m) ++n;
    }
    return n;
  };
  const double max_depth = 2 * options.pallet_depth_m + 0.8;
  int rack_number = 0;
  for (Segment& s : segments) {
    const std::vector<Row> rows = rows_of(s);
    const double v_lo = rows.front().v_m, v_hi = rows.back().v_m;
    const double depth = v_hi - v_lo + options.pole_width_m;
    if (depth > max_depth) {
      out.notes.push_back("a pole group " + format_number(depth) + " m deep (more than two pallets) dropped");
      for (const auto& p : s.poles_m) out.other_poles_m.push_back(p);
      continue;
    }
    double u_lo = INFINITY, u_hi = -INFINITY;
    for (const auto& row : rows) {
      u_lo = std::min(u_lo, row.u_m.front());
      u_hi = std::max(u_hi, row.u_m.back());
    }
    if (u_hi - u_lo < spacing * 0.9) {
      out.notes.push_back("a pole group shorter than one bay dropped");
      for (const auto& p : s.poles_m) out.other_poles_m.push_back(p);
      continue;
    }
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
    rack.pole_spacing_m = spacing;
    // Faces: the outer rows. A single rack has one open face: the one without structure (a wall)
    // right behind it; a double rack's faces are both open unless something stands there.
    struct Face {
      const Row* row;
      double sign;
      const char* side;
    };
    // With one row seen (the back hidden by goods or a wall), that row is the face, and either
    // side may be the open one.
    std::vector<Face> faces = {{&rows.back(), +1.0, "left"}, {&rows.front(), -1.0, "right"}};
    std::vector<std::pair<Face, std::size_t>> blocked;
    for (const Face& f : faces) {
      const double v_face = f.row->v_m + f.sign * options.pole_width_m / 2;
      blocked.push_back({f, points_beyond(s, v_face, f.sign, u_lo, u_hi)});
    }
    const double open_limit = 20.0 * (u_hi - u_lo);  // ~ a few points per metre: clutter, not a wall
    std::vector<Face> open;
    for (const auto& [f, n] : blocked) {
      if (static_cast<double>(n) < open_limit) open.push_back(f);
    }
    if (!rack.double_sided && open.size() > 1) {  // single: the face with less behind it
      open = {blocked[0].second <= blocked[1].second ? blocked[0].first : blocked[1].first};
    }
    for (const Face& f : open) {
      rack.accessible_sides.push_back(f.side);
      const double v_face = f.row->v_m + f.sign * options.pole_width_m / 2;
      const double v_slot = v_face - f.sign * options.pallet_depth_m / 2;
      const std::vector<double>& u = f.row->u_m;
      int bay = 0;
      for (std::size_t k = 1; k < u.size(); ++k) {
        const double gap = u[k] - u[k - 1];
        const int bays = std::max(1, static_cast<int>(std::lround(gap / spacing)));
        const double bay_length = gap / bays;
        const int per_bay = static_cast<int>(std::floor((bay_length - options.pole_width_m) / options.pallet_along_m + 1e-9));
        if (per_bay < 1) continue;  // two poles closer than a pallet: not a bay
        for (int b = 0; b < bays; ++b, ++bay) {
          const double u0 = u[k - 1] + b * bay_length + options.pole_width_m / 2;
          const double u1 = u[k - 1] + (b + 1) * bay_length - options.pole_width_m / 2;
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
            slot.center_m = {c.x(), c.y(), floor->floor_z_m(c.x(), c.y())};
            slot.yaw_rad = rack.yaw_rad;
            slot.along_m = options.pallet_along_m;
            slot.depth_m = options.pallet_depth_m;
            slot.score = 1.0 / bays;  // a bay bounded by two seen poles: 1; inferred across hidden ones: less
            out.slots.push_back(slot);
          }
        }
      }
    }
    out.racks.push_back(std::move(rack));
  }
  return finish();
}

}  // namespace semmap::shelves
