#pragma once
// Fixed-radius neighbour search over a point set: points bucketed in cubic cells of the search
// radius, a query scans the 27 cells around its own. For the shape classification, where every
// point asks for its neighbours within the same radius.

#include <cstdint>
#include <unordered_map>
#include <vector>

#include <Eigen/Core>

namespace semmap::shelves {

class RadiusGrid {
 public:
  RadiusGrid(const std::vector<Eigen::Vector3f>& points, float radius_m);
  // Indices of the points within radius_m of `query` (itself included when it is one of them).
  void neighbours(const Eigen::Vector3f& query, std::vector<std::uint32_t>& out) const;

 private:
  std::uint64_t key_of(const Eigen::Vector3f& p) const;
  static std::uint64_t pack(std::int64_t x, std::int64_t y, std::int64_t z);
  const std::vector<Eigen::Vector3f>& points_;
  float radius_m_;
  std::vector<std::uint32_t> order_;  // point indices sorted by cell
  std::unordered_map<std::uint64_t, std::pair<std::uint32_t, std::uint32_t>> cells_;  // cell -> [begin, end) in order_
};

}  // namespace semmap::shelves
