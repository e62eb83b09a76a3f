#pragma once
// Correlative scan matching in 2D (Olson, ICRA 2009): the best pose over (x, y, yaw) in a window
// around a guess, scoring each pose by the summed likelihood of the transformed scan points in a
// blurred raster of the map. No basin to fall out of, so it rescues registrations whose initial
// guess is a whole scan's motion off (sparse 2D laser logs without wheel odometry); the result is
// then refined by D2D-NDT. Planar: z, roll and pitch of the guess are kept.
//
// The search is exact: branch and bound over translations (Olson 2009 §IV; Hess et al., ICRA 2016,
// Cartographer's fast correlative matcher) with upper bounds from max-pooled copies of the raster,
// so it finds the same optimum as scoring every pose of the window (branch_and_bound = false, the
// reference the tests compare against) at a fraction of the cost, which is what lets the window be
// wide enough for logs that keep a scan per metre and turn 80 degrees between two scans.

#include <cmath>
#include <limits>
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
  // Penalty per point for leaving the guess (unitless, of a point's maximum likelihood 1), reached
  // penalty_distance_m or penalty_yaw_rad away from it and growing with the square of the distance:
  // breaks ties in favour of the guess along corridors. Its scales are not the window's, so a wider
  // window does not weaken it.
  double guess_penalty = 0.05;
  double penalty_distance_m = 1.5;  // m
  double penalty_yaw_rad = 0.8;     // rad
  bool branch_and_bound = true;     // false: score every pose of the window (same optimum, slower)
  // Negative evidence (per point, of a hit's 1): a scan point that lands where the map's own rays
  // passed through, away from any hit, scores -free_space_penalty instead of 0, so that a pose
  // which puts the scan's walls in the middle of a room the map saw empty loses to one that puts
  // them where nothing was seen. 0: positive evidence only. Needs the map built from scans with
  // their sensor origins (the constructor taking scans).
  double free_space_penalty = 0.0;
  std::optional<OptionError> Validate() const;
};

// The blurred map raster: likelihood exp(-d^2 / 2 sigma^2) of the nearest map point, on the plane.
class LikelihoodGrid2D {
 public:
  LikelihoodGrid2D() = default;
  // Throws std::invalid_argument when options.Validate() fails.
  LikelihoodGrid2D(const PointCloud& map, const CorrelativeOptions& options);
  // The same, and the rays of scans_map (map frame, each from its sensor_origin; map holds their
  // points) mark free space (options.free_space_penalty).
  LikelihoodGrid2D(const PointCloud& map, const std::vector<const PointCloud*>& scans_map, const CorrelativeOptions& options);
  bool empty() const { return width_ == 0; }
  double at(double x_m, double y_m) const;  // 0 outside the raster; negative in free space
  const CorrelativeOptions& options() const { return options_; }

 private:
  friend struct CorrelativeSearch;
  void build_pyramid();
  void mark_free_space(const std::vector<const PointCloud*>& scans_map);
  CorrelativeOptions options_;
  Eigen::Vector2d origin_m_ = Eigen::Vector2d::Zero();  // corner of cell (0, 0)
  int width_ = 0, height_ = 0;
  std::vector<float> likelihood_;  // row-major, row = y
  // For branch and bound: level k holds, for each block of 2^k x 2^k cells, the largest likelihood
  // in it, indexed by the block's lowest cell; padded by pyramid_pad_ cells below x and y so that
  // blocks that start outside the raster but reach into it are represented too.
  std::vector<std::vector<float>> pyramid_;
  int pyramid_pad_ = 0;
};

struct CorrelativeResult {
  Eigen::Isometry3d T_map_scan = Eigen::Isometry3d::Identity();
  double score = 0.0;  // mean likelihood per point at the best pose, in [0, 1]
  double objective = 0.0;  // score less the guess penalty per point: what the search maximised
  bool found = false;  // false: no point or an empty map
  std::size_t poses_scored = 0;  // full scores computed (the exhaustive search scores every pose)
};

// Mean raster value per point of `scan` (sensor frame) at T_map_scan: the search's score at one pose
// (0 for an empty scan or map).
double correlative_score_2d(const PointCloud& scan, const LikelihoodGrid2D& map, const Eigen::Isometry3d& T_map_scan);

// Best pose of `scan` (sensor frame) in the map raster within the window around the guess.
CorrelativeResult correlative_match_2d(const PointCloud& scan, const LikelihoodGrid2D& map,
                                       const Eigen::Isometry3d& guess_T_map_scan);

// Several answers: the best pose, then the best pose at least min_separation away (translation or
// yaw) from the answers before it, and so on, each as exact as the single search. An ambiguous
// scan (a corridor whose doors repeat, a junction turned by 90 deg) shows as a second answer that
// scores nearly as well as the first.
struct CorrelativeCandidateOptions {
  int count = 1;
  double min_separation_m = 1.0;                  // m
  double min_separation_rad = 15.0 * M_PI / 180;  // rad
  // Only answers whose objective is within this of the first (per point): the search prunes by it,
  // so an unambiguous scan costs little more than one search.
  double max_objective_gap = std::numeric_limits<double>::infinity();
  std::optional<OptionError> Validate() const;
};

// Best first; fewer than count when the window has no pose left (within the gap); empty for no
// point or an empty map.
// Throws std::invalid_argument when candidates.Validate() fails.
std::vector<CorrelativeResult> correlative_candidates_2d(const PointCloud& scan, const LikelihoodGrid2D& map,
                                                         const Eigen::Isometry3d& guess_T_map_scan,
                                                         const CorrelativeCandidateOptions& candidates);

}  // namespace semmap
