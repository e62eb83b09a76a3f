#include "semmap/shelves/face_evidence.hpp"

#include <algorithm>
#include <cmath>
#include <vector>

namespace semmap::shelves {
namespace {

constexpr double kFreeStripShare = 0.7;  // people, clutter and unseen patches cover the rest
constexpr double kOutsideSearch_m = 6.0;

}  // namespace

FaceEvidence::FaceEvidence(const BandCells& band, const BandCells& floor, double cell_m, double wall_clearance_m,
                           double free_strip_m)
    : band_(band), floor_(floor), cell_m_(cell_m), wall_clearance_m_(wall_clearance_m), free_strip_m_(free_strip_m) {}

template <typename Passes>
double FaceEvidence::share(const FaceLine& face, double from_m, double to_m, const Passes& passes) const {
  const Eigen::Vector2d along(std::cos(face.yaw_rad), std::sin(face.yaw_rad));
  const Eigen::Vector2d across(-std::sin(face.yaw_rad), std::cos(face.yaw_rad));
  const int steps = std::max(1, static_cast<int>((face.u_hi_m - face.u_lo_m) / cell_m_));
  const int samples = static_cast<int>(std::floor((to_m - from_m) / cell_m_ + 1e-9)) + 1;
  std::vector<Eigen::Vector2d> strip;
  strip.reserve(static_cast<std::size_t>(samples));
  int passing = 0;
  for (int k = 0; k < steps; ++k) {
    const double u = face.u_lo_m + (k + 0.5) * (face.u_hi_m - face.u_lo_m) / steps;
    strip.clear();
    for (int j = 0; j < samples; ++j) {
      strip.push_back(face.origin_m + along * u + across * (face.v_face_m + face.sign * (from_m + j * cell_m_)));
    }
    passing += passes(strip);
  }
  return static_cast<double>(passing) / steps;
}

double FaceEvidence::blocked_share(const FaceLine& face) const {
  return share(face, 0.25, wall_clearance_m_, [&](const std::vector<Eigen::Vector2d>& points) {
    return std::any_of(points.begin(), points.end(), [&](const Eigen::Vector2d& p) { return band_.contains(p); });
  });
}

double FaceEvidence::free_share(const FaceLine& face) const {
  return share(face, 0.3, 0.3 + free_strip_m_, [&](const std::vector<Eigen::Vector2d>& points) {
    const auto free_cells = std::count_if(points.begin(), points.end(), [&](const Eigen::Vector2d& p) {
      return floor_.contains(p) && !band_.contains(p);
    });
    return static_cast<double>(free_cells) >= kFreeStripShare * static_cast<double>(points.size());
  });
}

double FaceEvidence::seen_share(const FaceLine& face) const {
  return share(face, 0.3, kOutsideSearch_m, [&](const std::vector<Eigen::Vector2d>& points) {
    return std::any_of(points.begin(), points.end(),
                       [&](const Eigen::Vector2d& p) { return floor_.contains(p) || band_.contains(p); });
  });
}

}  // namespace semmap::shelves
