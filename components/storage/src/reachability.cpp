#include "semmap/storage/reachability.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <stdexcept>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "grid_masks.hpp"

namespace semmap::storage {
namespace {

// 255 where a robot centre can stand: farther than radius_m from every obstacle cell (outside the
// grid counts as one: nobody drives off the map).
cv::Mat standable(const OccupancyGrid& map, const std::vector<std::uint8_t>* added, double radius_m) {
  std::vector<std::uint8_t> obstacle(map.cells.size(), 0);
  for (std::size_t i = 0; i < map.cells.size(); ++i) {
    obstacle[i] = map.cells[i] < 0 || map.cells[i] >= 65 || (added && (*added)[i]);
  }
  cv::Mat out = detail::distance_to(map, obstacle, true) > radius_m;
  return out;
}

}  // namespace

ReachabilityCheck::ReachabilityCheck(const OccupancyGrid& map, double robot_radius_m, double min_part_m2)
    : map_(map), robot_radius_m_(robot_radius_m), min_part_m2_(min_part_m2) {
  if (!(std::isfinite(robot_radius_m) && robot_radius_m >= 0)) {
    throw std::invalid_argument("reachability: robot_radius_m must be finite and >= 0");
  }
  if (!(std::isfinite(min_part_m2) && min_part_m2 >= 0)) throw std::invalid_argument("reachability: min_part_m2 must be finite and >= 0");
  piece_.assign(map.cells.size(), 0);
  if (map.cells.empty()) return;
  cv::Mat labels;
  cv::connectedComponents(standable(map, nullptr, robot_radius_m), labels, 8, CV_32S);
  for (int y = 0; y < map.height; ++y) {
    for (int x = 0; x < map.width; ++x) {
      piece_[map.index(x, y)] = labels.at<int>(y, x);
      standable_cells_ += labels.at<int>(y, x) != 0;
    }
  }
}

ReachabilityChange ReachabilityCheck::change(const std::vector<std::uint8_t>& added_obstacles) const {
  if (added_obstacles.size() != map_.cells.size()) {
    throw std::invalid_argument("reachability: added_obstacles has " + std::to_string(added_obstacles.size()) +
                                " cells, the map " + std::to_string(map_.cells.size()));
  }
  ReachabilityChange change;
  const double cell_m2 = map_.resolution_m * map_.resolution_m;
  change.reachable_before_m2 = static_cast<double>(standable_cells_) * cell_m2;
  if (map_.cells.empty()) return change;
  cv::Mat labels;
  const int part_count = cv::connectedComponents(standable(map_, &added_obstacles, robot_radius_m_), labels, 8, CV_32S);
  // Each part lies inside one piece of before (obstacles were only added).
  std::vector<int> piece_of(static_cast<std::size_t>(part_count), 0);
  std::vector<std::size_t> part_cells(static_cast<std::size_t>(part_count), 0);
  std::size_t after_cells = 0;
  for (int y = 0; y < map_.height; ++y) {
    for (int x = 0; x < map_.width; ++x) {
      const int part = labels.at<int>(y, x);
      if (part == 0) continue;
      ++after_cells;
      piece_of[static_cast<std::size_t>(part)] = piece_[map_.index(x, y)];
      ++part_cells[static_cast<std::size_t>(part)];
    }
  }
  change.reachable_after_m2 = static_cast<double>(after_cells) * cell_m2;
  std::map<int, std::vector<std::size_t>> parts_of_piece;  // the parts that count, per piece
  for (int part = 1; part < part_count; ++part) {
    const std::size_t cells = part_cells[static_cast<std::size_t>(part)];
    if (static_cast<double>(cells) * cell_m2 >= min_part_m2_) parts_of_piece[piece_of[static_cast<std::size_t>(part)]].push_back(cells);
  }
  for (const auto& [piece, parts] : parts_of_piece) {
    if (parts.size() < 2) continue;
    ++change.pieces_split;
    const std::size_t total = std::accumulate(parts.begin(), parts.end(), std::size_t{0});
    change.cut_off_m2 += static_cast<double>(total - *std::max_element(parts.begin(), parts.end())) * cell_m2;
  }
  return change;
}

}  // namespace semmap::storage
