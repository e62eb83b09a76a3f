#include "semmap/shelves/shape_classification.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <stdexcept>

#include <Eigen/Eigenvalues>

#include "semmap/shelves/radius_grid.hpp"

namespace semmap::shelves {

std::optional<OptionError> ShapeOptions::Validate() const {
  if (auto e = require_positive("radius_m", radius_m)) return e;
  if (auto e = require_in_range("line_threshold", line_threshold, 0.0, 1.0)) return e;
  if (auto e = require_positive("vertical_dominance", vertical_dominance)) return e;
  if (auto e = require_positive("planar_threshold_m2", planar_threshold_m2)) return e;
  if (auto e = require_in_range("floor_normal_min_z", floor_normal_min_z, 0.0, 1.0)) return e;
  if (auto e = require_in_range("wall_normal_max_z", wall_normal_max_z, 0.0, floor_normal_min_z)) return e;
  if (auto e = require_in_range("min_neighbours", min_neighbours, 3, 1000000)) return e;
  return std::nullopt;
}

namespace {

ShapeClass shape_of(const Eigen::Vector3f* const* neighbours, std::size_t n, const ShapeOptions& o) {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (std::size_t k = 0; k < n; ++k) mean += neighbours[k]->cast<double>();
  mean /= static_cast<double>(n);
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (std::size_t k = 0; k < n; ++k) {
    const Eigen::Vector3d d = neighbours[k]->cast<double>() - mean;
    cov += d * d.transpose();
  }
  cov /= static_cast<double>(n);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver;
  solver.computeDirect(cov);
  const Eigen::Vector3d l = solver.eigenvalues().cwiseMax(0.0);  // ascending
  if (l(2) <= 0) return ShapeClass::kUneven;
  if (l(1) / l(2) < o.line_threshold) {
    const Eigen::Vector3d e3 = solver.eigenvectors().col(2);
    const bool vertical = std::abs(e3.z()) > o.vertical_dominance * std::abs(e3.x()) &&
                          std::abs(e3.z()) > o.vertical_dominance * std::abs(e3.y());
    return vertical ? ShapeClass::kPole : ShapeClass::kLine;
  }
  if (l(0) >= o.planar_threshold_m2) return ShapeClass::kUneven;
  const double nz = std::abs(solver.eigenvectors().col(0).z());
  if (nz > o.floor_normal_min_z) return ShapeClass::kFloor;
  if (nz < o.wall_normal_max_z) return ShapeClass::kWall;
  return ShapeClass::kSlope;
}

}  // namespace

std::vector<ShapeClass> classify_shapes(const std::vector<Eigen::Vector3f>& points, const ShapeOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("shape classification: " + e->field + ": " + e->rule);
  const auto r = static_cast<float>(options.radius_m);
  const RadiusGrid grid(points, r);
  const float sigma = r / 3.0f;
  const float inv_two_sigma2 = 1.0f / (2.0f * sigma * sigma);
  std::vector<std::array<float, kShapeClassCount>> votes(points.size(), std::array<float, kShapeClassCount>{});
  std::vector<std::uint32_t> neighbours;
  std::vector<const Eigen::Vector3f*> neighbour_points;
  for (std::size_t i = 0; i < points.size(); ++i) {
    grid.neighbours(points[i], neighbours);
    if (static_cast<int>(neighbours.size()) < options.min_neighbours) continue;
    neighbour_points.clear();
    for (std::uint32_t j : neighbours) neighbour_points.push_back(&points[j]);
    const auto c = static_cast<std::size_t>(shape_of(neighbour_points.data(), neighbour_points.size(), options));
    for (std::uint32_t j : neighbours) votes[j][c] += std::exp(-(points[j] - points[i]).squaredNorm() * inv_two_sigma2);
  }
  std::vector<ShapeClass> classes(points.size(), ShapeClass::kUneven);
  for (std::size_t i = 0; i < points.size(); ++i) {
    const auto& v = votes[i];
    const auto best = std::max_element(v.begin(), v.end());
    if (*best > 0) classes[i] = static_cast<ShapeClass>(best - v.begin());
  }
  return classes;
}

}  // namespace semmap::shelves
