#pragma once
// The top view of the pole band (pole_detection.hpp's band_cells_m) as a set of cells, to ask
// whether a rack's structure (beams, goods) runs on between two points or along a face.

#include <cstdint>
#include <unordered_set>
#include <vector>

#include <Eigen/Core>

namespace semmap::shelves {

class BandCells {
 public:
  BandCells(const std::vector<Eigen::Vector2f>& centres_m, double cell_m);

  bool contains(const Eigen::Vector2d& p_m) const;
  // True when no stretch of a-b longer than max_gap_m lacks band cells within lateral_m of the
  // line (what the sensor did not see leaves short gaps; an aisle across is wider).
  bool continuous(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, double lateral_m, double max_gap_m) const;

 private:
  std::uint64_t key(double x_m, double y_m) const;
  double cell_m_;
  std::unordered_set<std::uint64_t> cells_;
};

}  // namespace semmap::shelves
