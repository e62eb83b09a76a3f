#pragma once
// Correlative scan matching in 2D (Olson, ICRA 2009): an exhaustive search over (x, y, yaw) in a
// window around a guess, scoring each pose by the summed likelihood of the transformed scan
// points in a blurred raster of the map. No basin to fall out of, so it rescues registrations whose
// initial guess is a whole scan's motion off (sparse 2D laser logs without wheel odometry); the
// result is then refined by D2D-NDT. Planar: z, roll and pitch of the guess are kept.

#include <optional>
#include <vector>

#include <Eigen/Geometry>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"

namespace semmap {

struct CorrelativeOptions {
  double cell_m = 0.1;              // m, raster cell; also the translation step of the search
  double sigma_m = 0.15;            // m, the blur of the map points (sensor noise + cell size)
  double window_xy_m = 1.5;         // m, half-width of the translation search
  double window_yaw_rad = 0.8;      // rad, half-width of the yaw search (~45 deg)
  double yaw_step_rad = 0.0175;     // rad (1 deg)
  // Penalty per point for leaving the guess, at the window's edge (unitless, of a point's maximum
  // likelihood 1): breaks ties in favour of the guess along corridors.
  double guess_penalty = 0.05;
  std::optional<OptionError> Validate() const;
};

// The blurred map raster: likelihood exp(-d^2 / 2 sigma^2) of the nearest map point, on the plane.
class LikelihoodGrid2D {
 public:
  LikelihoodGrid2D() = default;
  // Throws std::invalid_argument when options.Validate() fails.
  LikelihoodGrid2D(const PointCloud& map, const CorrelativeOptions& options);
  bool empty() const { return width_ == 0; }
  double at(double x_m, double y_m) const;  // 0 outside the raster
  const CorrelativeOptions& options() const { return options_; }

 private:
  friend struct CorrelativeSearch;
  CorrelativeOptions options_;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();  // corner of cell (0, 0)
  int width_ = 0, height_ = 0;
  std::vector<float> likelihood_;  // row-major, row = y
};

struct CorrelativeResult {
  Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
  double score = 0.0;  // mean likelihood per point at the best pose, in [0, 1]
  bool found = false;  // false: no point or an empty map
};

// Best pose of `scan` (sensor frame) in the map raster within the window around the guess.
CorrelativeResult correlative_match_2d(const PointCloud& scan, const LikelihoodGrid2D& map,
                                       const Eigen::Isometry3d& guess_T_map_scan);

}  // namespace semmap
