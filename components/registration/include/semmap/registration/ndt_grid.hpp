#pragma once
// NDT grid: a point cloud summarised by one Gaussian (mean, covariance) per occupied voxel
// (Biber & Strasser 2003; Magnusson 2009). Cells live in a hash map keyed by packed integer
// voxel indices, so memory follows the occupied volume, not the bounding box.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"

namespace semmap {

struct NdtGridOptions {
  double resolution_m = 1.0;          // m, edge of a cubic cell
  int min_points_per_cell = 5;        // cells with fewer points are dropped (count)
  double min_eigenvalue_ratio = 0.01; // smallest eigenvalues clamped to >= ratio * largest (unitless)
  double min_variance_m2 = 0.0;       // m^2, absolute eigenvalue floor (widens thin cells; 0 = off)
  // 2D mode for z = 0 data: cells are keyed on (x, y) only and the degenerate axis is regularised
  // by the same eigenvalue clamp.
  bool planar = false;

  std::optional<OptionError> Validate() const;
};

struct NdtCell {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();              // m
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();    // m^2, regularised (positive definite)
  Eigen::Matrix3d sample_covariance = Eigen::Matrix3d::Zero(); // m^2, before regularisation, 1/(n-1)
  Eigen::Vector3i index = Eigen::Vector3i::Zero();             // voxel index
  std::size_t count = 0;                                       // points in the cell
};

class NdtGrid {
 public:
  NdtGrid() = default;
  // Builds the grid; NaN/inf points are ignored. Throws std::invalid_argument when
  // options.Validate() fails.
  NdtGrid(const PointCloud& cloud, const NdtGridOptions& options);

  const NdtGridOptions& options() const { return options_; }
  double resolution() const { return options_.resolution_m; }
  const std::vector<NdtCell>& cells() const { return cells_; }
  std::size_t size() const { return cells_.size(); }
  bool empty() const { return cells_.empty(); }
  std::size_t finite_points() const { return finite_points_; }  // points that entered the grid

  // Voxel index of a point (z index is 0 in planar mode).
  Eigen::Vector3i index_of(const Eigen::Vector3d& p) const;
  // The kept cell with this index, or nullptr.
  const NdtCell* find(const Eigen::Vector3i& index) const;
  const NdtCell* find_containing(const Eigen::Vector3d& p) const { return find(index_of(p)); }

  static std::uint64_t pack(const Eigen::Vector3i& index);

 private:
  NdtGridOptions options_;
  std::vector<NdtCell> cells_;
  std::unordered_map<std::uint64_t, std::uint32_t> lookup_;
  std::size_t finite_points_ = 0;
};

}  // namespace semmap
