#include "semmap/occupancy/occupancy_render.hpp"

#include "semmap/occupancy/map_comparison.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace semmap::occupancy {
namespace {

// Cells 1 to 4 pixels each, so that small maps stay legible and the longest side <= max_pixels.
int pixels_per_cell(const OccupancyGrid& grid, int max_pixels, const std::string& path) {
  if (grid.width <= 0 || grid.height <= 0) throw std::invalid_argument(path + ": the occupancy grid is empty");
  return std::max(1, std::min(4, max_pixels / std::max(grid.width, grid.height)));
}

void write_image(const std::string& path, const cv::Mat& image, const char* what) {
  bool written = false;
  try {
    written = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw std::runtime_error(path + ": cannot write the " + what);
}

}  // namespace

void write_occupancy_png(const std::string& path, const OccupancyGrid& grid, const Trajectory& trajectory_map,
                         int max_pixels) {
  const int scale = pixels_per_cell(grid, max_pixels, path);
  cv::Mat cells(grid.height, grid.width, CV_8UC3);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const std::int8_t v = grid.at(x, y);
      const uchar grey = v == OccupancyGrid::kUnknown ? 205 : v >= 65 ? 0 : v <= 25 ? 255 : 128;
      cells.at<cv::Vec3b>(grid.height - 1 - y, x) = cv::Vec3b(grey, grey, grey);
    }
  }
  cv::Mat image;
  cv::resize(cells, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  const auto pixel = [&](const Eigen::Vector3d& p) {
    const Eigen::Vector2d c = (p.head<2>() - Eigen::Vector2d(grid.origin_x_m, grid.origin_y_m)) / grid.resolution_m;
    return cv::Point(static_cast<int>(c.x() * scale), static_cast<int>((grid.height - c.y()) * scale));
  };
  for (std::size_t i = 1; i < trajectory_map.size(); ++i) {
    cv::line(image, pixel(trajectory_map[i - 1].T_frame_body.translation()),
             pixel(trajectory_map[i].T_frame_body.translation()), cv::Scalar(200, 90, 0), std::max(1, scale / 2),
             cv::LINE_AA);
  }
  write_image(path, image, "occupancy image");
}

void write_comparison_png(const std::string& path, const OccupancyGrid& estimate, const OccupancyGrid& reference,
                          int max_pixels) {
  const int scale = pixels_per_cell(estimate, max_pixels, path);
  cv::Mat cells(estimate.height, estimate.width, CV_8UC3);
  for (int y = 0; y < estimate.height; ++y) {
    for (int x = 0; x < estimate.width; ++x) {
      const std::int8_t e = estimate.at(x, y);
      const std::int8_t r = reference_label(estimate, x, y, reference);
      cv::Vec3b colour(205, 205, 205);  // BGR
      if (e != OccupancyGrid::kUnknown) {
        const bool eo = e >= 65;
        if (r == OccupancyGrid::kUnknown) colour = eo ? cv::Vec3b(80, 80, 80) : cv::Vec3b(230, 230, 230);
        else if (eo == (r >= 65)) colour = eo ? cv::Vec3b(0, 0, 0) : cv::Vec3b(255, 255, 255);
        else colour = eo ? cv::Vec3b(220, 60, 0) : cv::Vec3b(0, 0, 230);
      }
      cells.at<cv::Vec3b>(estimate.height - 1 - y, x) = colour;
    }
  }
  cv::Mat image;
  cv::resize(cells, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  write_image(path, image, "comparison image");
}

}  // namespace semmap::occupancy
