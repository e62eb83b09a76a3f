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
  return std::nullopt;
}

namespace {
constexpr std::int64_t kBias = std::int64_t{1} << 20;  // 21 bits per axis
constexpr std::int64_t kMask = (std::int64_t{1} << 21) - 1;

struct Accumulator {
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  Eigen::Matrix3d sum_sq = Eigen::Matrix3d::Zero();
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();  // first point: centring keeps precision
  Eigen::Vector3i index = Eigen::Vector3i::Zero();
  std::size_t count = 0;
};
}  // namespace

std::uint64_t NdtGrid::pack(const Eigen::Vector3i& index) {
  const auto x = static_cast<std::uint64_t>((std::int64_t{index.x()} + kBias) & kMask);
  const auto y = static_cast<std::uint64_t>((std::int64_t{index.y()} + kBias) & kMask);
  const auto z = static_cast<std::uint64_t>((std::int64_t{index.z()} + kBias) & kMask);
  return (x << 42) | (y << 21) | z;
}

Eigen::Vector3i NdtGrid::index_of(const Eigen::Vector3d& p) const {
  const double inv = 1.0 / options_.resolution_m;
  const auto clampi = [](double v) {
    const double c = std::floor(v);
    const double lim = static_cast<double>(kBias - 1);
    return static_cast<int>(c < -lim ? -lim : (c > lim ? lim : c));
  };
  return {clampi(p.x() * inv), clampi(p.y() * inv), options_.planar ? 0 : clampi(p.z() * inv)};
}

const NdtCell* NdtGrid::find(const Eigen::Vector3i& index) const {
  const auto it = lookup_.find(pack(index));
  return it == lookup_.end() ? nullptr : &cells_[it->second];
}

NdtGrid::NdtGrid(const PointCloud& cloud, const NdtGridOptions& options) : options_(options) {
  if (auto e = options.Validate()) throw std::invalid_argument("NdtGridOptions." + e->field + " " + e->rule);
  std::unordered_map<std::uint64_t, Accumulator> acc;
  acc.reserve(cloud.points.size() / 4 + 16);
  for (const Eigen::Vector3f& pf : cloud.points) {
    if (!pf.allFinite()) continue;
    const Eigen::Vector3d p = pf.cast<double>();
    const Eigen::Vector3i idx = index_of(p);
    Accumulator& a = acc[pack(idx)];
    if (a.count == 0) {
      a.origin = p;
      a.index = idx;
    }
    const Eigen::Vector3d d = p - a.origin;
    a.sum += d;
    a.sum_sq.noalias() += d * d.transpose();
    ++a.count;
    ++finite_points_;
  }
  cells_.reserve(acc.size());
  lookup_.reserve(acc.size());
  const auto min_count = static_cast<std::size_t>(options.min_points_per_cell);
  for (const auto& [key, a] : acc) {
    if (a.count < min_count) continue;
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
    if (!(largest > 1e-12)) continue;  // all points identical: no usable distribution
    const double floor_value = std::max(options.min_eigenvalue_ratio * largest, options.min_variance_m2);
    for (int i = 0; i < 3; ++i) ev[i] = ev[i] < floor_value ? floor_value : ev[i];
    cell.covariance = es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
    lookup_.emplace(key, static_cast<std::uint32_t>(cells_.size()));
    cells_.push_back(cell);
  }
}

}  // namespace semmap
