#include "semmap/places/ndt_histogram.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>

#include "semmap/registration/ndt_grid.hpp"

namespace semmap::places {

std::optional<OptionError> NdtHistogramOptions::Validate() const {
  if (auto e = require_positive("cell_m", cell_m)) return e;
  if (!std::isfinite(cell_m)) return OptionError{"cell_m", "must be a finite number (got " + std::to_string(cell_m) + ")"};
  if (min_points_per_cell < 4) {
    return OptionError{"min_points_per_cell",
                       "must be >= 4: a covariance needs more points than dimensions (got " +
                           std::to_string(min_points_per_cell) + ")"};
  }
  if (!std::isfinite(linear_ratio) || !std::isfinite(planar_ratio)) {
    return OptionError{std::isfinite(linear_ratio) ? "planar_ratio" : "linear_ratio", "must be a finite number"};
  }
  if (linear_ratio <= 1.0) return OptionError{"linear_ratio", "must be > 1 (got " + std::to_string(linear_ratio) + ")"};
  if (planar_ratio <= 1.0) return OptionError{"planar_ratio", "must be > 1 (got " + std::to_string(planar_ratio) + ")"};
  if (auto e = require_positive("planar_azimuth_bins", planar_azimuth_bins)) return e;
  if (planar_azimuth_bins % 2 != 0) {
    return OptionError{"planar_azimuth_bins", "must be even, so that walls perpendicular to the dominant direction fall "
                                              "in a sector's middle, not on a sector edge (got " +
                                                  std::to_string(planar_azimuth_bins) + ")"};
  }
  if (auto e = require_positive("planar_elevation_rings", planar_elevation_rings)) return e;
  if (auto e = require_in_range("cap_elevation_deg", cap_elevation_deg, 1e-6, 90.0)) return e;
  if (auto e = require_positive("spherical_bins", spherical_bins)) return e;
  if (auto e = require_in_range("perpendicular_tie_ratio", perpendicular_tie_ratio, 0.0, 1.0)) return e;
  for (std::size_t i = 0; i < range_limits_m.size(); ++i) {
    if (!(range_limits_m[i] > 0.0) || (i > 0 && !(range_limits_m[i] > range_limits_m[i - 1]))) {
      return OptionError{"range_limits_m", "must be positive and increasing (entry " + std::to_string(i) + " is " +
                                               std::to_string(range_limits_m[i]) + ")"};
    }
  }
  return std::nullopt;
}

namespace {

constexpr double kPi = std::numbers::pi;
// Normals closer than this to the horizontal count as walls when the dominant direction is sought.
constexpr double kWallElevationRad = 30.0 * kPi / 180.0;
constexpr int kAzimuthModeBins = 180;  // 1 degree: the resolution of the dominant direction
constexpr int kAzimuthModeSmoothing = 3;  // +-3 degrees: normals of one wall scatter by a few degrees
// A rival direction counts as perpendicular to the mode within 90 +- 20 degrees.
constexpr int kPerpendicularSlackBins = 20;

struct ClassifiedCell {
  enum class Shape { kLinear, kPlanar, kSpherical } shape = Shape::kSpherical;
  int band = 0;
  double range_m = 0.0;                                // of the cell's mean from the sensor
  Eigen::Vector3d normal = Eigen::Vector3d::UnitZ();  // planar only, z >= 0
  double planarity_log = 0.0;                          // spherical only: log(lambda2 / lambda1)
};

double azimuth_mod_pi(const Eigen::Vector3d& n) {
  double a = std::atan2(n.y(), n.x());
  a = std::fmod(a, kPi);
  if (a < 0) a += kPi;
  return a;
}

double elevation(const Eigen::Vector3d& n) { return std::asin(std::clamp(std::abs(n.z()), 0.0, 1.0)); }

}  // namespace

namespace {

std::vector<ClassifiedCell> classified_cells(const PointCloud& scan_sensor, const NdtHistogramOptions& options) {
  NdtGridOptions grid_options;
  grid_options.resolution_m = options.cell_m;
  grid_options.min_points_per_cell = options.min_points_per_cell;
  const NdtGrid grid(scan_sensor, grid_options);
  std::vector<ClassifiedCell> cells;
  cells.reserve(grid.size());
  const Eigen::Vector3d origin = scan_sensor.sensor_origin;
  for (const NdtCell& cell : grid.cells()) {
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(cell.sample_covariance);
    if (solver.info() != Eigen::Success) continue;
    // Ascending: l1 <= l2 <= l3. Products, not ratios, so zero eigenvalues (noise-free data) are fine.
    const Eigen::Vector3d l = solver.eigenvalues().cwiseMax(0.0);
    ClassifiedCell c;
    const double range_m = (cell.mean - origin).norm();
    c.range_m = range_m;
    c.band = static_cast<int>(std::upper_bound(options.range_limits_m.begin(), options.range_limits_m.end(), range_m) -
                              options.range_limits_m.begin());
    if (l(2) > options.linear_ratio * l(1)) {
      c.shape = ClassifiedCell::Shape::kLinear;
    } else if (l(1) > options.planar_ratio * l(0)) {
      c.shape = ClassifiedCell::Shape::kPlanar;
      c.normal = solver.eigenvectors().col(0).normalized();
      if (c.normal.z() < 0) c.normal = -c.normal;
    } else {
      c.shape = ClassifiedCell::Shape::kSpherical;
      c.planarity_log = (l(0) > 0.0 && l(1) > 0.0) ? std::log(l(1) / l(0)) : 0.0;
    }
    cells.push_back(c);
  }
  return cells;
}

bool is_wall(const ClassifiedCell& c) {
  return c.shape == ClassifiedCell::Shape::kPlanar && elevation(c.normal) < kWallElevationRad;
}

// Half width of the window the dominant direction is refined in.
constexpr double kRefineWindowRad = (kAzimuthModeSmoothing + 0.5) * kPi / kAzimuthModeBins;

// Mean offset from `centre_rad` (mod 180 degrees) of the wall azimuths within the refine window; 0 when none.
double mean_offset_near(const std::vector<ClassifiedCell>& cells, double centre_rad) {
  double offset_sum = 0.0;
  int offset_count = 0;
  for (const ClassifiedCell& c : cells) {
    if (!is_wall(c)) continue;
    const double offset = std::remainder(azimuth_mod_pi(c.normal) - centre_rad, kPi);  // in [-pi/2, pi/2]
    if (std::abs(offset) <= kRefineWindowRad) {
      offset_sum += offset;
      ++offset_count;
    }
  }
  return offset_count > 0 ? offset_sum / offset_count : 0.0;
}

double wrap_mod_pi(double a) {
  a = std::fmod(a, kPi);
  return a < 0 ? a + kPi : a;
}

// Mean range of the wall cells within the refine window of `centre_rad` (mod 180 degrees).
double mean_wall_range_near(const std::vector<ClassifiedCell>& cells, double centre_rad) {
  double sum = 0.0;
  int count = 0;
  for (const ClassifiedCell& c : cells) {
    if (!is_wall(c) || std::abs(std::remainder(azimuth_mod_pi(c.normal) - centre_rad, kPi)) > kRefineWindowRad) continue;
    sum += c.range_m;
    ++count;
  }
  return count > 0 ? sum / count : std::numeric_limits<double>::infinity();
}

// The dominant wall direction: mode of the wall normals' azimuth modulo 180 degrees in a 1 degree
// histogram smoothed over +-3 degrees, refined to the mean azimuth inside the winning window (so
// it does not depend on how a wall's normals straddle a bin edge). nullopt without wall cells.
//
// Near-ties: where two wall directions about 90 degrees apart hold nearly as many cells (an aisle
// end, a corner, a hall walled on two sides), the larger count alone flips between neighbouring
// scans, and with it which walls land in sector 0. When the strongest direction 90 +- 20 degrees
// from the mode holds at least tie_ratio of the mode's count, a rule that does not depend on the
// heading decides: the direction whose walls are nearer the sensor on average (docs/methods/places.md).
std::optional<double> dominant_wall_azimuth(const std::vector<ClassifiedCell>& cells, double tie_ratio) {
  std::array<double, kAzimuthModeBins> azimuth_counts{};
  int walls = 0;
  for (const ClassifiedCell& c : cells) {
    if (!is_wall(c)) continue;
    ++walls;
    const int b = std::min(kAzimuthModeBins - 1, static_cast<int>(azimuth_mod_pi(c.normal) / kPi * kAzimuthModeBins));
    azimuth_counts[static_cast<std::size_t>(b)] += 1.0;
  }
  if (walls == 0) return std::nullopt;
  std::array<double, kAzimuthModeBins> smoothed{};
  int best_bin = 0;
  for (int b = 0; b < kAzimuthModeBins; ++b) {
    for (int d = -kAzimuthModeSmoothing; d <= kAzimuthModeSmoothing; ++d) {
      smoothed[static_cast<std::size_t>(b)] += azimuth_counts[static_cast<std::size_t>((b + d + kAzimuthModeBins) % kAzimuthModeBins)];
    }
    if (smoothed[static_cast<std::size_t>(b)] > smoothed[static_cast<std::size_t>(best_bin)]) best_bin = b;
  }
  const auto mode_of = [](int bin) { return (bin + 0.5) * kPi / kAzimuthModeBins; };
  double mode_rad = mode_of(best_bin);
  if (tie_ratio > 0.0) {
    // The strongest direction roughly perpendicular to the mode.
    int rival_bin = -1;
    for (int b = 0; b < kAzimuthModeBins; ++b) {
      const int apart = std::abs(b - best_bin);
      if (std::min(apart, kAzimuthModeBins - apart) < kAzimuthModeBins / 2 - kPerpendicularSlackBins) continue;
      if (rival_bin < 0 || smoothed[static_cast<std::size_t>(b)] > smoothed[static_cast<std::size_t>(rival_bin)]) rival_bin = b;
    }
    if (rival_bin >= 0 && smoothed[static_cast<std::size_t>(rival_bin)] >= tie_ratio * smoothed[static_cast<std::size_t>(best_bin)] &&
        mean_wall_range_near(cells, mode_of(rival_bin)) < mean_wall_range_near(cells, mode_rad)) {
      mode_rad = mode_of(rival_bin);
    }
  }
  return wrap_mod_pi(mode_rad + mean_offset_near(cells, mode_rad));
}

PointCloud turned_about_sensor(const PointCloud& scan, double yaw_rad) {
  PointCloud out = scan;
  const Eigen::Matrix3f r = Eigen::AngleAxisf(static_cast<float>(yaw_rad), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  const Eigen::Vector3f o = scan.sensor_origin.cast<float>();
  for (Eigen::Vector3f& p : out.points) p = r * (p - o) + o;
  return out;
}

}  // namespace

NdtHistogram ndt_histogram(const PointCloud& scan_sensor, const NdtHistogramOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("NdtHistogramOptions." + e->field + ": " + e->rule);
  std::vector<ClassifiedCell> cells = classified_cells(scan_sensor, options);

  NdtHistogram out;
  out.bins = Eigen::VectorXd::Zero(options.size());
  out.cells = static_cast<int>(cells.size());
  if (cells.empty()) return out;

  // Rotation invariance: the scan is turned so that its dominant wall direction points along x and
  // the NDT grid is built again, so a wall cuts the axis-aligned cells the same way whatever the
  // robot's heading (without this second pass a turned wall straddles more cells and the shape
  // counts move by more than the default delta; docs/methods/places.md). Azimuths are then measured
  // in the turned frame, from the dominant direction refined there.
  double reference_rad = 0.0;  // azimuth of sector 0's centre in the frame of `cells`
  if (const std::optional<double> dominant = dominant_wall_azimuth(cells, options.perpendicular_tie_ratio)) {
    cells = classified_cells(turned_about_sensor(scan_sensor, -*dominant), options);
    out.cells = static_cast<int>(cells.size());
    if (cells.empty()) return out;
    reference_rad = mean_offset_near(cells, 0.0);
    out.dominant_azimuth_rad = wrap_mod_pi(*dominant + reference_rad);
  }

  const int per_band = options.bins_per_band();
  const double cap_rad = options.cap_elevation_deg * kPi / 180.0;
  const double ring_rad = cap_rad / options.planar_elevation_rings;
  const double sector_rad = kPi / options.planar_azimuth_bins;
  const double spherical_step = std::log(options.planar_ratio) / options.spherical_bins;
  for (const ClassifiedCell& c : cells) {
    int bin = 0;
    switch (c.shape) {
      case ClassifiedCell::Shape::kLinear:
        bin = 0;
        ++out.linear;
        break;
      case ClassifiedCell::Shape::kPlanar: {
        ++out.planar;
        const double e = elevation(c.normal);
        if (e >= cap_rad) {
          bin = 1 + options.planar_bins() - 1;
        } else {
          const int ring = std::min(options.planar_elevation_rings - 1, static_cast<int>(e / ring_rad));
          // Sector 0 is centred on the dominant direction; with an even sector count the
          // perpendicular direction is a sector's centre too, not an edge.
          const double relative = wrap_mod_pi(azimuth_mod_pi(c.normal) - reference_rad + 0.5 * sector_rad);
          const int sector = std::min(options.planar_azimuth_bins - 1, static_cast<int>(relative / sector_rad));
          bin = 1 + ring * options.planar_azimuth_bins + sector;
        }
        break;
      }
      case ClassifiedCell::Shape::kSpherical: {
        ++out.spherical;
        const int s = std::clamp(static_cast<int>(c.planarity_log / spherical_step), 0, options.spherical_bins - 1);
        bin = 1 + options.planar_bins() + s;
        break;
      }
    }
    out.bins(c.band * per_band + bin) += 1.0;
  }
  out.bins /= static_cast<double>(cells.size());
  return out;
}

double histogram_distance(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  if (a.size() != b.size()) {
    throw std::invalid_argument("histogram_distance: descriptors of different sizes (" + std::to_string(a.size()) +
                                " and " + std::to_string(b.size()) + "): made with different options");
  }
  return (a - b).norm();
}

}  // namespace semmap::places
