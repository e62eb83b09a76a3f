#pragma once
// Lidar odometry by scan-to-local-map D2D-NDT registration with a soft motion prior (seed §2).
//
// Each scan is range-cropped and voxel-filtered, then registered against an NDT map of the last
// few keyframes (in the odometry frame), starting from a motion prediction: the constant-velocity
// extrapolation of the last two poses, or the wheel-odometry increment when one is given. The same
// prediction with its covariance is the soft prior (D2D-NDT-SC). When the sensor has moved more than
// keyframe_translation_m or turned more than keyframe_rotation_rad since the last keyframe, the scan
// becomes a keyframe and the local map is rebuilt. See docs/methods/mapping.md for the defaults.

#include <cstdint>
#include <deque>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/keyframe.hpp"
#include "semmap/core/options.hpp"
#include "semmap/registration/correlative_2d.hpp"
#include "semmap/registration/d2d_registration.hpp"
#include "semmap/registration/floor_height.hpp"

namespace semmap::odometry {

struct LidarOdometryOptions {
  // The scan-to-map registration (planar for 2D lasers). Eigenvalue floor 0.01, not the pairwise
  // default 0.05: the local map's cells hold many points, so thin cells are real surfaces, and on
  // the simulated warehouses 0.05 let the odometry drift ~5x more (docs/methods/mapping.md).
  // Coarse levels converge fully (factor 1, not 10): with loose coarse levels the 0.5 m level
  // locked onto its cell grid along an aisle and the odometry stood still for 10 m of driving
  // (16 x 360-beam scans, simulated Coop warehouse).
  RegistrationOptions registration = [] {
    RegistrationOptions r;
    r.min_eigenvalue_ratio = 0.01;
    r.coarse_tolerance_factor = 1.0;
    return r;
  }();
  // 3D lidars (registration.planar false) register on these levels, with coarse levels converged to
  // coarse_tolerance_factor_3d x the tolerances, instead of registration.resolutions_m and
  // registration.coarse_tolerance_factor, which the planar (2D laser) path keeps. Chosen on the
  // shipped worlds (coop_like, orkla_like, two_halls; docs/methods/mapping.md): against {2, 1, 0.5}
  // at factor 1, 1.4-2.0x the scans/s at the same or lower ATE. The 1 m level mostly re-converged
  // what the 2 m level had found (coop_like: 22 Newton iterations a scan, now 9).
  std::vector<double> resolutions_3d_m = {2.0, 0.5};
  double coarse_tolerance_factor_3d = 10.0;
  // 3D lidars: a scan predicted by constant velocity (no wheel odometry at this scan) registers on
  // a level of this size first (m; 0: none; ignored unless coarser than resolutions_3d_m's first).
  // At the start of an in-place turn the guess is a few degrees off, outside the 2 m level's basin
  // from a local map (coop_like without wheel odometry: 0.61 m ATE, 0.036 m with the level); the
  // wheel increment is close enough not to need it. The local map keeps this level's grid too.
  // Chosen on coop_like (docs/performance.md, "Odometry beside KISS-ICP").
  double coarse_level_without_wheel_m = 4.0;
  // 3D lidars: the scan's cells on the floor (its height found in the scan, estimate_floor_z)
  // constrain height, roll and pitch only. The rings a spinning lidar draws on the floor move with
  // it and pulled each scan after a keyframe back towards that keyframe's pose (open_103 without
  // wheel odometry: a stand-still at every keyframe, 1.36 m ATE; docs/performance.md).
  bool floor_cells_height_only = true;
  FloorHeightOptions floor;
  double min_range_m = 0.5;              // m, closer returns are the robot itself
  double max_range_m = 60.0;             // m
  double voxel_m = 0.2;                  // m, leaf of the scan's voxel filter (0: off)
  double keyframe_translation_m = 1.0;   // m, delta of the seed
  double keyframe_rotation_rad = 0.2618; // rad (15 deg)
  int local_map_keyframes = 8;           // keyframes in the local map (count)
  bool use_prior = true;                 // add the motion prediction as a soft prior
  // Standard deviation of the motion prediction per scan: the prior's covariance (m, rad).
  double prior_sigma_translation_m = 0.1;
  double prior_sigma_rotation_rad = 0.02;
  // Floors on the keyframe edge's standard deviations, which keep an over-confident registration
  // Hessian from dominating the pose graph (m, rad).
  double edge_sigma_min_translation_m = 0.02;
  double edge_sigma_min_rotation_rad = 0.002;
  // Without wheel odometry and in planar mode: find the scan's pose in a blurred raster of the
  // local map by exhaustive search around the prediction (correlative scan matching, Olson 2009),
  // then refine with D2D from there: for sparse logs (CARMEN keeps a scan per ~1 m / 30 deg) whose
  // constant-velocity guess is off by a whole scan's motion at every start and stop, outside
  // D2D's basin. ~20 ms per 180-beam scan; off by default, on in the 2D laser defaults.
  bool correlative_2d = false;
  CorrelativeOptions correlative;
  // correlative_2d: D2D's answer is dropped for the search's when the raster scores it lower by
  // more than this (mean value per point).
  double d2d_max_score_loss = 0.05;
  // candidates() only (several hypotheses): where the constant-velocity guess turns more than this
  // from the last pose, the search also runs around the last pose, and its answer may start a branch
  // (never the greedy choice): a robot that turned fast and then stopped, or a log that kept only
  // every second scan, leaves the guess off by a whole turn (rad; 0: off). Its objective carries the
  // guess penalty from the last pose, the stop hypothesis' own guess, not from the prediction.
  double still_seed_turn_rad = 0.0;

  std::optional<OptionError> Validate() const;
  // What scans are registered with: registration, with the 3D levels and coarse tolerance above
  // unless registration.planar.
  RegistrationOptions scan_registration() const;
};

// What one scan produced.
struct OdometryStep {
  std::int64_t stamp_ns = 0;
  Eigen::Isometry3d T_odom_sensor = Eigen::Isometry3d::Identity();
  Covariance6 covariance = Covariance6::Zero();  // of T_odom_sensor against the local map
  bool registered = false;  // false for the first scan and when registration failed (prediction kept)
  bool converged = false;
  int iterations = 0;
  double score = 0.0;
  double time_ms = 0.0;     // filtering + registration (+ local map rebuild on a keyframe)
  std::size_t points = 0;   // after cropping and filtering
  std::string message;      // the registration's, or why the scan was skipped
  std::optional<Keyframe> keyframe;  // set when this scan became a keyframe
  // The motion prediction, and (correlative_2d) the search's answer D2D started from with its score
  // (mean likelihood per point in [0, 1]; negative when no search ran).
  Eigen::Isometry3d T_odom_sensor_predicted = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d T_odom_sensor_matched = Eigen::Isometry3d::Identity();
  double match_score = -1.0;
  bool d2d_rejected = false;  // D2D's refinement scored worse than the match and was dropped
};

class LidarOdometry {
 public:
  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit LidarOdometry(const LidarOdometryOptions& options);

  // One scan in the sensor frame, in stamp order. wheel_T_odom_sensor: the wheel odometry's pose at
  // this stamp (its own frame); when given, the increment since the previous scan predicts the motion.
  OdometryStep process(const PointCloud& scan_sensor,
                       const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor = std::nullopt);

  // For several hypotheses (multi_hypothesis_odometry.hpp): the correlative search's answers for
  // the next scan around this odometry's prediction (empty where process() would not search: no
  // correlative_2d, not planar, first scan, no point), and process() from one of them instead of
  // the search's best. A copy of the object is a branch: the local map is shared until one of the
  // copies adds a keyframe. With still_seed_turn_rad, candidates() also holds the best answer
  // around the last pose, after the others.
  std::vector<CorrelativeResult> candidates(const PointCloud& scan_sensor, const CorrelativeCandidateOptions& candidates) const;
  OdometryStep process_from(const PointCloud& scan_sensor, const CorrelativeResult& match);

  const LidarOdometryOptions& options() const { return options_; }
  std::size_t keyframe_count() const { return next_keyframe_id_; }

 private:
  OdometryStep process_impl(const PointCloud& scan_sensor, const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor,
                            const CorrelativeResult* given_match);
  PointCloud filtered(const PointCloud& scan_sensor) const;
  Eigen::Isometry3d prediction(const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) const;
  bool searches_correlatively(const std::optional<Eigen::Isometry3d>& wheel_T_odom_sensor) const;
  void add_keyframe(const PointCloud& scan, std::int64_t stamp_ns, OdometryStep& step);
  void rebuild_local_map();

  LidarOdometryOptions options_;
  std::vector<NdtGridOptions> grid_options_;  // the map's levels: coarse_level_without_wheel_m first, when set
  bool has_coarse_level_ = false;
  std::deque<PointCloud> local_keyframes_odom_;  // the local map's keyframes, odometry frame
  // Shared between copies (branches) and replaced, never changed, when the local map is rebuilt.
  std::shared_ptr<const std::vector<NdtGrid>> map_grids_;  // one per resolution
  std::shared_ptr<const LikelihoodGrid2D> map_raster_;     // correlative_2d only
  std::optional<Eigen::Isometry3d> T_odom_last_;      // previous scan
  std::optional<Eigen::Isometry3d> T_odom_before_;    // the one before (constant velocity)
  std::optional<Eigen::Isometry3d> wheel_last_;       // wheel pose at the previous scan
  Eigen::Isometry3d T_odom_keyframe_ = Eigen::Isometry3d::Identity();
  std::uint64_t next_keyframe_id_ = 0;
};

}  // namespace semmap::odometry
