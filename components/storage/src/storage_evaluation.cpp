#include "semmap/storage/storage_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "grid_masks.hpp"
#include "semmap/occupancy/map_comparison.hpp"

namespace semmap::storage {

StorageEvaluation evaluate_storage(const OccupancyGrid& storage, const OccupancyGrid& truth_map,
                                   const OccupancyGrid& structure, const OccupancyGrid& rack_goods,
                                   const OccupancyGrid& clutter, const std::vector<Eigen::Vector2d>& people_m,
                                   double flow_halfwidth_m) {
  StorageEvaluation e;
  e.cell_area_m2 = storage.resolution_m * storage.resolution_m;
  e.min_distance_to_flow_m = std::numeric_limits<double>::infinity();
  e.min_distance_to_structure_m = std::numeric_limits<double>::infinity();
  const float res = static_cast<float>(storage.resolution_m);

  // Where people were and where structure is, on the storage grid; distances by transform (cell
  // centre to the nearest marked cell's centre). A person's cell is the one holding the position.
  auto distance_to_marked = [&](const cv::Mat& marked) {
    cv::Mat src = marked == 0, dist;  // zeros where marked
    cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
    return cv::Mat(dist * res);
  };
  cv::Mat people(storage.height, storage.width, CV_8U, cv::Scalar(0));
  for (const Eigen::Vector2d& p : people_m) {
    if (const auto cell = storage.cell_at_m(p)) people.at<std::uint8_t>(cell->y(), cell->x()) = 255;
  }
  cv::Mat structure_cells(storage.height, storage.width, CV_8U, cv::Scalar(0));
  for (int y = 0; y < storage.height; ++y) {
    for (int x = 0; x < storage.width; ++x) {
      if (occupancy::reference_label(storage, x, y, structure) == OccupancyGrid::kOccupied ||
          occupancy::reference_label(storage, x, y, rack_goods) == OccupancyGrid::kOccupied) {
        structure_cells.at<std::uint8_t>(y, x) = 255;
      }
    }
  }
  const bool any_people = cv::countNonZero(people) > 0, any_structure = cv::countNonZero(structure_cells) > 0;
  const cv::Mat to_people = any_people ? distance_to_marked(people) : cv::Mat();
  const cv::Mat to_structure = any_structure ? distance_to_marked(structure_cells) : cv::Mat();

  for (int y = 0; y < storage.height; ++y) {
    for (int x = 0; x < storage.width; ++x) {
      if (storage.at(x, y) < 65) continue;
      ++e.storage_cells;
      const std::int8_t truth = occupancy::reference_label(storage, x, y, truth_map);
      const bool on_structure = structure_cells.at<std::uint8_t>(y, x) != 0;
      const bool on_clutter = occupancy::reference_label(storage, x, y, clutter) == OccupancyGrid::kOccupied;
      const double to_flow = any_people ? to_people.at<float>(y, x) : std::numeric_limits<double>::infinity();
      const bool on_flow = to_flow <= flow_halfwidth_m;
      e.min_distance_to_flow_m = std::min(e.min_distance_to_flow_m, to_flow);
      if (any_structure) e.min_distance_to_structure_m = std::min<double>(e.min_distance_to_structure_m, to_structure.at<float>(y, x));
      e.on_structure += on_structure;
      e.on_clutter += on_clutter;
      e.on_flow += on_flow;
      e.unknown_in_truth += truth == OccupancyGrid::kUnknown;
      e.free_and_quiet += truth == OccupancyGrid::kFree && !on_structure && !on_clutter && !on_flow;
    }
  }
  return e;
}

StorageBlockingEvaluation evaluate_storage_blocking(const OccupancyGrid& storage, const OccupancyGrid& truth_map,
                                                    const std::vector<std::vector<Eigen::Vector2d>>& paths,
                                                    double path_distance_m, double robot_radius_m, double min_part_m2) {
  if (!(std::isfinite(path_distance_m) && path_distance_m >= 0)) {
    throw std::invalid_argument("evaluate_storage_blocking: path_distance_m must be finite and >= 0");
  }
  StorageBlockingEvaluation e;
  const double cell_m2 = storage.resolution_m * storage.resolution_m;
  if (!paths.empty() && !storage.cells.empty()) {
    const cv::Mat to_path = detail::distance_to(storage, detail::rasterised_paths(storage, paths), false);
    std::size_t near = 0;
    for (int y = 0; y < storage.height; ++y) {
      for (int x = 0; x < storage.width; ++x) near += storage.at(x, y) >= 65 && to_path.at<float>(y, x) <= path_distance_m;
    }
    e.near_path_m2 = static_cast<double>(near) * cell_m2;
  }
  // The storage resampled into the truth's cells (nearest: the cell under each truth cell's centre).
  std::vector<std::uint8_t> stored(truth_map.cells.size(), 0);
  for (int y = 0; y < truth_map.height; ++y) {
    for (int x = 0; x < truth_map.width; ++x) {
      const auto cell = storage.cell_at_m(truth_map.cell_centre_m(x, y));
      stored[truth_map.index(x, y)] = cell && storage.at(cell->x(), cell->y()) >= 65;
    }
  }
  e.reachability = ReachabilityCheck(truth_map, robot_radius_m, min_part_m2).change(stored);
  return e;
}

}  // namespace semmap::storage
