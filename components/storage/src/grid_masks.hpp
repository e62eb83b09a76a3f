#pragma once
// Masks drawn into a grid and distances to them (internal to the storage library): the robots'
// driven paths, and the distance transform the finder, the reachability check and the evaluation
// share.

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include <Eigen/Core>
#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "semmap/core/occupancy_grid.hpp"

namespace semmap::storage::detail {

// 1 on the cells the paths cross (segments drawn between consecutive poses).
inline std::vector<std::uint8_t> rasterised_paths(const OccupancyGrid& grid, const std::vector<std::vector<Eigen::Vector2d>>& paths) {
  cv::Mat mask(grid.height, grid.width, CV_8U, cv::Scalar(0));
  const double c = std::cos(grid.origin_yaw_rad), s = std::sin(grid.origin_yaw_rad);
  const auto to_cell = [&](const Eigen::Vector2d& p_m) {
    const Eigen::Vector2d d = p_m - Eigen::Vector2d(grid.origin_x_m, grid.origin_y_m);
    // Clamped far outside the grid, so that a stray pose cannot overflow cv::Point (cv::line clips).
    const double gx = std::clamp((c * d.x() + s * d.y()) / grid.resolution_m - 0.5, -1e6, 1e6);
    const double gy = std::clamp((-s * d.x() + c * d.y()) / grid.resolution_m - 0.5, -1e6, 1e6);
    return cv::Point(static_cast<int>(std::lround(gx)), static_cast<int>(std::lround(gy)));
  };
  for (const auto& path : paths) {
    for (std::size_t i = 0; i < path.size(); ++i) {
      if (!path[i].allFinite()) continue;
      const cv::Point a = to_cell(path[i]);
      const cv::Point b = i + 1 < path.size() && path[i + 1].allFinite() ? to_cell(path[i + 1]) : a;
      cv::line(mask, a, b, cv::Scalar(1), 1, cv::LINE_8);
    }
  }
  std::vector<std::uint8_t> out(grid.cells.size(), 0);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) out[grid.index(x, y)] = mask.at<std::uint8_t>(y, x);
  }
  return out;
}

// Distance (m) from each cell centre to the nearest cell centre where `zero_where` is 1; with
// outside_counts, everything outside the grid counts as such a cell. Row-major as the grid.
inline cv::Mat distance_to(const OccupancyGrid& grid, const std::vector<std::uint8_t>& zero_where, bool outside_counts) {
  cv::Mat src(grid.height + 2, grid.width + 2, CV_8U, cv::Scalar(outside_counts ? 0 : 255));
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) src.at<std::uint8_t>(y + 1, x + 1) = zero_where[grid.index(x, y)] ? 0 : 255;
  }
  cv::Mat dist;
  cv::distanceTransform(src, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  return dist(cv::Rect(1, 1, grid.width, grid.height)) * static_cast<float>(grid.resolution_m);
}

}  // namespace semmap::storage::detail
