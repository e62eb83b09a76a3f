#include "semmap/registration/ndt_grid.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <Eigen/Eigenvalues>

namespace semmap {

std::optional<OptionError> NdtGridOptions::Validate() const {
  if (!std::isfinite(resolution_m)) return OptionError{"resolution_m", "must be finite"};
  if (auto e = require_positive("resolution_m", resolution_m)) return e;
  if (auto e = require_in_range("min_points_per_cell", min_points_per_cell, 3, 1000000)) return e;
  if (auto e = require_in_range("min_eigenvalue_ratio", min_eigenvalue_ratio, 1e-9, 1.0)) return e;
  if (auto e = require_non_negative("min_variance_m2", min_variance_m2)) return e;
  if (floor_z_m && !std::isfinite(*floor_z_m)) return OptionError{"floor_z_m", "must be finite"};
  if (auto e = require_non_negative("floor_band_m", floor_band_m)) return e;
  if (auto e = require_non_negative("floor_max_sigma_z_m", floor_max_sigma_z_m)) return e;
  if (auto e = require_positive("floor_widen_cells", floor_widen_cells)) return e;
  return std::nullopt;
}

namespace {
struct Accumulator {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // first point: centring keeps precision
  Eigen::Vector3i index = Eigen::Vector3i::Zero();
  std::size_t count = 0;
};
}  // namespace

NdtGrid::NdtGrid(const PointCloud& cloud, const NdtGridOptions& options) : options_(options) {
  if (auto e = options.Validate()) throw std::invalid_argument("NdtGridOptions." + e->field + " " + e->rule);
  // Cells keep the order in which the cloud first reaches them, so a grid does not depend on a
  // hash function's iteration order.
  lookup_ = FlatIndexMap(cloud.points.size() / 4);
  std::vector<Accumulator> acc;
  acc.reserve(cloud.points.size() / 4 + 16);
  for (const Eigen::Vector3f& pf : cloud.points) {
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    const Eigen::Vector3i idx = index_of(p);
    const auto [slot, inserted] = lookup_.try_emplace(pack(idx), static_cast<std::uint32_t>(acc.size()));
    if (inserted) {
      acc.emplace_back();
      acc.back().origin = p;
      acc.back().index = idx;
    }
    Accumulator& a = acc[slot];
    const Eigen::Vector3d d = p - a.origin;
    a.sum += d;
    a.sum_sq.noalias() += d * d.transpose();
    ++a.count;
    ++finite_points_;
  }
  cells_.reserve(acc.size());
  const auto min_count = static_cast<std::size_t>(options.min_points_per_cell);
  const bool has_floor = !options.planar && options.floor_z_m.has_value();
  const double floor_z = has_floor ? *options.floor_z_m : 0.0;
  const double floor_var_xy = std::pow(options.floor_widen_cells * options.resolution_m, 2);
  const double floor_max_var_z = options.floor_max_sigma_z_m * options.floor_max_sigma_z_m;
  // A voxel whose points give no cell keeps kNoCell, so find() tells it from an empty voxel's miss.
  const auto make_cell = [&](const Accumulator& a) -> std::optional<NdtCell> {
    if (a.count < min_count) return std::nullopt;
    const double n = static_cast<double>(a.count);
    const Eigen::Vector3d mean_d = a.sum / n;
    NdtCell cell;
    cell.mean = a.origin + mean_d;
    cell.sample_covariance = (a.sum_sq - n * mean_d * mean_d.transpose()) / (n - 1.0);
    cell.sample_covariance = 0.5 * (cell.sample_covariance + cell.sample_covariance.transpose()).eval();
    cell.index = a.index;
    cell.count = a.count;
    Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(cell.sample_covariance);
    Eigen::Vector3d ev = es.eigenvalues();
    const double largest = ev.maxCoeff();
    if (!(largest > 1e-12)) return std::nullopt;  // all points identical: no usable distribution
    const double floor_value = std::max(options.min_eigenvalue_ratio * largest, options.min_variance_m2);
    for (int i = 0; i < 3; ++i) ev[i] = ev[i] < floor_value ? floor_value : ev[i];
    cell.covariance = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    if (has_floor && std::abs(cell.mean.z() - floor_z) <= options.floor_band_m &&
        cell.sample_covariance(2, 2) <= floor_max_var_z) {
      const double z_var = cell.covariance(2, 2);
      cell.covariance = Eigen::Vector3d(floor_var_xy, floor_var_xy, z_var).asDiagonal();
    }
    return cell;
  };
  for (const Accumulator& a : acc) {
    std::optional<NdtCell> cell = make_cell(a);
    lookup_.assign(pack(a.index), cell ? static_cast<std::uint32_t>(cells_.size()) : kNoCell);
    if (cell) cells_.push_back(std::move(*cell));
  }
}

}  // namespace semmap
