#include "semmap/occupancy/ground_plane.hpp"

#include <cmath>
#include <random>

#include <Eigen/Eigenvalues>

#include "semmap/core/format.hpp"

namespace semmap::occupancy {

std::optional<OptionError> GroundOptions::Validate() const {
  if (auto e = require_non_negative("min_below_sensor_m", min_below_sensor_m)) return e;
  if (auto e = require_positive("inlier_distance_m", inlier_distance_m)) return e;
  if (auto e = require_in_range("max_tilt_rad", max_tilt_rad, 0.0, M_PI / 4)) return e;
  if (auto e = require_in_range("iterations", iterations, 1, 1000000)) return e;
  if (auto e = require_positive("max_candidates", max_candidates)) return e;
  if (auto e = require_positive("min_inliers", min_inliers)) return e;
  return std::nullopt;
}

std::optional<GroundPlane> estimate_ground_plane(const std::vector<Eigen::Vector3d>& candidates_map_m,
                                                 const GroundOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("ground plane: " + e->field + ": " + e->rule);
  std::mt19937 rng(options.seed);
  std::vector<Eigen::Vector3d> points = candidates_map_m;
  if (points.size() > options.max_candidates) {
    std::shuffle(points.begin(), points.end(), rng);
    points.resize(options.max_candidates);
  }
  if (points.size() < options.min_inliers || points.size() < 3) return std::nullopt;

  const double cos_max_tilt = std::cos(options.max_tilt_rad);
  std::uniform_int_distribution<std::size_t> pick(0, points.size() - 1);
  GroundPlane best;
  for (int it = 0; it < options.iterations; ++it) {
    const Eigen::Vector3d& a = points[pick(rng)];
    const Eigen::Vector3d& b = points[pick(rng)];
    const Eigen::Vector3d& c = points[pick(rng)];
    Eigen::Vector3d n = (b - a).cross(c - a);
    const double norm = n.norm();
    if (norm < 1e-9) continue;
    n /= norm;
    if (n.z() < 0) n = -n;
    if (n.z() < cos_max_tilt) continue;
    const double offset = -n.dot(a);
    std::size_t inliers = 0;
    for (const auto& p : points) inliers += std::abs(n.dot(p) + offset) < options.inlier_distance_m;
    if (inliers > best.inliers) best = {n, offset, inliers};
  }
  if (best.inliers < options.min_inliers) return std::nullopt;

  // Least squares over the inliers: the plane through their centroid, normal = least eigenvector.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  std::vector<const Eigen::Vector3d*> inliers;
  for (const auto& p : points) {
    if (std::abs(best.height_m(p)) < options.inlier_distance_m) {
      inliers.push_back(&p);
      mean += p;
    }
  }
  mean /= static_cast<double>(inliers.size());
  Eigen::Matrix3d scatter = Eigen::Matrix3d::Zero();
  for (const auto* p : inliers) scatter += (*p - mean) * (*p - mean).transpose();
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> solver(scatter);
  Eigen::Vector3d n = solver.eigenvectors().col(0);
  if (n.z() < 0) n = -n;
  if (n.z() < cos_max_tilt) n = best.normal_up;  // a degenerate inlier set: keep the RANSAC plane
  return GroundPlane{n, -n.dot(mean), inliers.size()};
}

}  // namespace semmap::occupancy
