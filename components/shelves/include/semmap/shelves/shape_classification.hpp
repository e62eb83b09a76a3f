#pragma once
// The local-shape classification of seed §3.1, steps 1-5: per point, the covariance of its
// neighbours within radius r and its eigenvalues λ1 <= λ2 <= λ3 (eigenvectors e1, e2, e3):
//   line   when λ2 / λ3 < line_threshold; a pole when the line's direction e3 is vertical
//          (|e3.z| > vertical_dominance |e3.x| and > vertical_dominance |e3.y|);
//   planar when not a line and λ1 < planar_threshold_m2: floor, wall or slope by the normal e1;
//   uneven otherwise.
// The seed prints the line test as λ2/λ1 < t_l, which can never hold for t_l < 1 when λ1 <= λ2;
// its thresholds (0.25 strict, 0.75 loose) fit λ2/λ3, the ratio implemented here: a line has one
// large eigenvalue, so λ2/λ3 is small.
// Each point's class is then voted to it and its neighbours with a Gaussian weight of standard
// deviation r/3 (near zero at the neighbourhood's edge); every point takes its top vote.

#include <cstdint>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"

namespace semmap::shelves {

enum class ShapeClass : std::uint8_t { kPole, kLine, kFloor, kWall, kSlope, kUneven };
constexpr int kShapeClassCount = 6;

struct ShapeOptions {
  double radius_m = 0.35;            // r
  double line_threshold = 0.25;      // t_l, on λ2/λ3
  double vertical_dominance = 2.0;   // a pole's direction: |z| > 2|x| and |z| > 2|y|
  double planar_threshold_m2 = 0.0025;  // t_t on λ1: a surface within about ±5 cm is planar
  double floor_normal_min_z = 0.94;  // |e1.z| above this: floor (within 20 deg of level)
  double wall_normal_max_z = 0.34;   // |e1.z| below this: wall (within 20 deg of vertical); between: slope
  int min_neighbours = 5;            // fewer: no shape to speak of, the point casts no vote

  std::optional<OptionError> Validate() const;
};

// The class of every point after the vote.
std::vector<ShapeClass> classify_shapes(const std::vector<Eigen::Vector3f>& points, const ShapeOptions& options);

}  // namespace semmap::shelves
