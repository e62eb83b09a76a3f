#pragma once
// NDT grid: a point cloud summarised by one Gaussian (mean, covariance) per occupied voxel
// (Biber & Strasser 2003; Magnusson 2009). Cells live in a hash map keyed by packed integer
// voxel indices, so memory follows the occupied volume, not the bounding box.

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/flat_index_map.hpp"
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
  // A floor at this height (m, grid frame; estimate_floor_z): a cell whose mean lies within
  // floor_band_m of it and whose points spread less than floor_max_sigma_z_m vertically gets a
  // horizontal spread of floor_widen_cells x resolution_m, so that it constrains height, roll and
  // pitch but not where the sensor is on the floor (floor_height.hpp says why). Not in planar mode.
  std::optional<double> floor_z_m;
  double floor_band_m = 0.15;
  double floor_max_sigma_z_m = 0.05;
  double floor_widen_cells = 2.0;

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
  Eigen::Vector3i index_of(const Eigen::Vector3d& p) const {
    const double inv = 1.0 / options_.resolution_m;
    const auto clamped = [](double v) {
      constexpr double limit = static_cast<double>((std::int64_t{1} << 20) - 1);  // pack()'s 21 bits
      const double c = std::floor(v);
      return static_cast<int>(c < -limit ? -limit : (c > limit ? limit : c));
    };
    return {clamped(p.x() * inv), clamped(p.y() * inv), options_.planar ? 0 : clamped(p.z() * inv)};
  }
  // The kept cell with this index, or nullptr.
  const NdtCell* find(const Eigen::Vector3i& index) const {
    const std::optional<std::uint32_t> slot = lookup_.find(pack(index));
    return slot && *slot != kNoCell ? &cells_[*slot] : nullptr;
  }
  const NdtCell* find_containing(const Eigen::Vector3d& p) const { return find(index_of(p)); }

  // 21 bits per axis (indices are clamped to +-2^20 by index_of), so a key is < 2^63.
  static std::uint64_t pack(const Eigen::Vector3i& index) {
    constexpr std::int64_t bias = std::int64_t{1} << 20;
    constexpr std::int64_t mask = (std::int64_t{1} << 21) - 1;
    const auto x = static_cast<std::uint64_t>((std::int64_t{index.x()} + bias) & mask);
    const auto y = static_cast<std::uint64_t>((std::int64_t{index.y()} + bias) & mask);
    const auto z = static_cast<std::uint64_t>((std::int64_t{index.z()} + bias) & mask);
    return (x << 42) | (y << 21) | z;
  }

 private:
  NdtGridOptions options_;
  std::vector<NdtCell> cells_;
  static constexpr std::uint32_t kNoCell = ~std::uint32_t{0};  // a voxel with points but no kept cell
  FlatIndexMap lookup_;
  std::size_t finite_points_ = 0;
};

}  // namespace semmap
