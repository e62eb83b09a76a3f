#include "semmap/shelves/radius_grid.hpp"

#include <algorithm>
#include <cmath>

namespace semmap::shelves {

std::uint64_t RadiusGrid::pack(std::int64_t x, std::int64_t y, std::int64_t z) {
  // 21 bits per axis (offset so that negative cells pack too): ±1e6 cells, ±350 km at 0.35 m.
  constexpr std::int64_t kOffset = 1 << 20;
  return (static_cast<std::uint64_t>(x + kOffset) << 42) | (static_cast<std::uint64_t>(y + kOffset) << 21) |
         static_cast<std::uint64_t>(z + kOffset);
}

std::uint64_t RadiusGrid::key_of(const Eigen::Vector3f& p) const {
  return pack(static_cast<std::int64_t>(std::floor(p.x() / radius_m_)),
              static_cast<std::int64_t>(std::floor(p.y() / radius_m_)),
              static_cast<std::int64_t>(std::floor(p.z() / radius_m_)));
}

RadiusGrid::RadiusGrid(const std::vector<Eigen::Vector3f>& points, float radius_m) : points_(points), radius_m_(radius_m) {
  std::vector<std::pair<std::uint64_t, std::uint32_t>> keyed(points.size());
  for (std::size_t i = 0; i < points.size(); ++i) keyed[i] = {key_of(points[i]), static_cast<std::uint32_t>(i)};
  std::sort(keyed.begin(), keyed.end());
  order_.resize(points.size());
  for (std::size_t i = 0; i < keyed.size(); ++i) {
    order_[i] = keyed[i].second;
    auto& range = cells_[keyed[i].first];
    if (i == 0 || keyed[i - 1].first != keyed[i].first) range.first = static_cast<std::uint32_t>(i);
    range.second = static_cast<std::uint32_t>(i + 1);
  }
}

void RadiusGrid::neighbours(const Eigen::Vector3f& query, std::vector<std::uint32_t>& out) const {
  out.clear();
  const float r2 = radius_m_ * radius_m_;
  const auto cx = static_cast<std::int64_t>(std::floor(query.x() / radius_m_));
  const auto cy = static_cast<std::int64_t>(std::floor(query.y() / radius_m_));
  const auto cz = static_cast<std::int64_t>(std::floor(query.z() / radius_m_));
  for (std::int64_t dz = -1; dz <= 1; ++dz) {
    for (std::int64_t dy = -1; dy <= 1; ++dy) {
      for (std::int64_t dx = -1; dx <= 1; ++dx) {
        const auto it = cells_.find(pack(cx + dx, cy + dy, cz + dz));
        if (it == cells_.end()) continue;
        for (std::uint32_t k = it->second.first; k < it->second.second; ++k) {
          const std::uint32_t i = order_[k];
          if ((points_[i] - query).squaredNorm() <= r2) out.push_back(i);
        }
      }
    }
  }
}

}  // namespace semmap::shelves
