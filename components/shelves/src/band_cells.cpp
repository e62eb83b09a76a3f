#include "semmap/shelves/band_cells.hpp"

#include <cmath>

namespace semmap::shelves {

BandCells::BandCells(const std::vector<Eigen::Vector2f>& centres_m, double cell_m) : cell_m_(cell_m) {
  for (const auto& c : centres_m) cells_.insert(key(c.x(), c.y()));
}

bool BandCells::contains(const Eigen::Vector2d& p_m) const { return cells_.count(key(p_m.x(), p_m.y())) > 0; }

bool BandCells::continuous(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, double lateral_m, double max_gap_m) const {
  const Eigen::Vector2d d = b_m - a_m;
  const double length = d.norm();
  if (length <= 0) return true;
  const Eigen::Vector2d dir = d / length, normal(-dir.y(), dir.x());
  const int steps = static_cast<int>(length / cell_m_);
  const int lateral_steps = static_cast<int>(std::ceil(lateral_m / cell_m_));
  int missing = 0;
  for (int k = 1; k < steps; ++k) {
    bool seen = false;
    for (int l = -lateral_steps; l <= lateral_steps && !seen; ++l) {
      seen = contains(a_m + dir * (k * cell_m_) + normal * (l * cell_m_));
    }
    missing = seen ? 0 : missing + 1;
    if (missing * cell_m_ > max_gap_m) return false;
  }
  return true;
}

std::uint64_t BandCells::key(double x_m, double y_m) const {
  const auto cx = static_cast<std::int32_t>(std::floor(x_m / cell_m_));
  const auto cy = static_cast<std::int32_t>(std::floor(y_m / cell_m_));
  return (static_cast<std::uint64_t>(static_cast<std::uint32_t>(cx)) << 32) | static_cast<std::uint32_t>(cy);
}

}  // namespace semmap::shelves
