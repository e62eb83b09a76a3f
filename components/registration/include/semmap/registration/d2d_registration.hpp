#pragma once
// D2D-NDT registration (Stoyanov, Magnusson, Andreasson, Lilienthal, IJRR 2012): both clouds become
// NDT grids and the cost sums, over pairs of a transformed source cell and its nearest target
// cells, d1 * exp(-d2/2 * mu^T (R Cs R^T + Ct)^-1 mu) (d1 < 0). Optional soft prior (D2D-NDT-SC,
// Andreasson et al., IROS 2017): an ego-motion estimate with covariance added to the cost as
// 0.5 * e^T Sigma^-1 e. Newton steps with a positive-definite Hessian approximation and
// backtracking (Armijo) line search, coarse to fine over the resolutions.

#include <optional>
#include <span>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/registration/ndt_grid.hpp"

namespace semmap {

struct RegistrationOptions {
  std::vector<double> resolutions_m = {2.0, 1.0, 0.5};  // m, run in the order given (coarse to fine)
  int max_iterations = 30;                 // Newton iterations per resolution
  double translation_tolerance_m = 1e-3;   // m, stop when a step moves less than this ...
  double rotation_tolerance_rad = 1e-4;    // rad, ... and rotates less than this
  // The two tolerances are multiplied by this on every level but the last (unitless, >= 1): a
  // coarse level only has to reach the basin of the next one (10: 1 cm / 0.06 deg steps).
  double coarse_tolerance_factor = 10.0;
  int min_points_per_cell = 5;             // cells with fewer points are dropped (count)
  // Covariance eigenvalue clamp: eigenvalues >= ratio * largest (unitless). 0.05 (sigma_min >=
  // 0.22 sigma_max, ~3 cm in a 0.5 m cell) rather than PCL's 0.01: fine cells hold only a handful of
  // voxel-filtered points, whose estimated plane thickness is noise; at 0.01 a few such cells with
  // over-confident normals bias roll and yaw (velodyne_pair: 0.31 deg at 0.01, 0.15 deg at 0.05).
  double min_eigenvalue_ratio = 0.05;
  // Eigenvalue floor (sigma_fraction * resolution)^2: thin (planar) cells get a thickness that
  // grows with the resolution, which widens the basin of the coarse levels (unitless; 0 = off).
  double min_sigma_fraction = 0.0;
  int neighbours = 2;                      // target cells paired with each source cell, in [1, 8]
  double outlier_ratio = 0.55;             // sets d1, d2 of the Gaussian-plus-uniform score (PCL's value)
  double max_step_translation_m = 0.0;     // m, per-step cap; 0 means resolution / 2
  double max_step_rotation_rad = 0.1;      // rad, per-step cap
  bool planar = false;                     // SE(2): only x, y, yaw are estimated (z, roll, pitch kept)

  std::optional<OptionError> Validate() const;
};

struct RegistrationPrior {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  Covariance6 covariance = Covariance6::Identity();  // tangent at the prior, perturbation on the right
};

struct RegistrationResult {
  Eigen::Isometry3d T_target_source = Eigen::Isometry3d::Identity();
  bool converged = false;   // the finest resolution stopped on the tolerances or at a minimum
  int iterations = 0;       // Newton iterations over all resolutions
  double score = 0.0;       // -cost of the D2D term at the finest resolution (>= 0, larger is better)
  std::size_t pairs = 0;    // cell pairs at the finest resolution
  // Inverse of the (approximate) cost Hessian at the solution, tangent with right perturbation.
  // In planar mode the z, roll, pitch rows and columns are zero.
  Covariance6 covariance = Covariance6::Zero();
  std::string message;      // why it stopped
};

// Builds grids at every resolution and registers source to target.
RegistrationResult register_d2d(const PointCloud& source, const PointCloud& target,
                                const Eigen::Isometry3d& initial_T_target_source,
                                const RegistrationOptions& options,
                                const std::optional<RegistrationPrior>& prior = std::nullopt);

// Prebuilt grids: one source and one target grid per resolution, in the order they are run
// (options.resolutions_m is not used here; each pair must share a resolution). Lets odometry reuse
// the target map grid.
RegistrationResult register_d2d(std::span<const NdtGrid> source_grids,
                                std::span<const NdtGrid> target_grids,
                                const Eigen::Isometry3d& initial_T_target_source,
                                const RegistrationOptions& options,
                                const std::optional<RegistrationPrior>& prior = std::nullopt);

// The grid options register_d2d uses at one resolution.
NdtGridOptions grid_options_for(const RegistrationOptions& options, double resolution_m);

}  // namespace semmap
