#include "semmap/storage/storage_render.hpp"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace semmap::storage {

void write_storage_png(const std::string& path, const OccupancyGrid& decluttered, const StorageResult& result,
                       int max_pixels) {
  if (decluttered.width <= 0 || decluttered.height <= 0) throw std::runtime_error(path + ": the map is empty");
  const int scale = std::max(1, max_pixels / std::max(decluttered.width, decluttered.height));
  cv::Mat image(decluttered.height, decluttered.width, CV_8UC3);
  for (int y = 0; y < decluttered.height; ++y) {
    const int row = decluttered.height - 1 - y;  // north up
    for (int x = 0; x < decluttered.width; ++x) {
      const std::size_t i = decluttered.index(x, y);
      const std::int8_t c = decluttered.cells[i];
      cv::Vec3b colour = c < 0 ? cv::Vec3b(160, 160, 160) : c >= 65 ? cv::Vec3b(0, 0, 0) : cv::Vec3b(255, 255, 255);
      if (result.busy[i]) colour = cv::Vec3b(190, 190, 255);
      if (result.storage[i]) colour = cv::Vec3b(0, 220, 255);  // yellow (BGR)
      image.at<cv::Vec3b>(row, x) = colour;
    }
  }
  if (scale > 1) cv::resize(image, image, cv::Size(), scale, scale, cv::INTER_NEAREST);
  const double px_per_m = scale / decluttered.resolution_m;
  const int arm = std::max(3, static_cast<int>(0.3 * px_per_m));
  for (const Eigen::Vector2d& p : result.busy_locations_m) {
    const auto cell = decluttered.cell_at_m(p);
    if (!cell) continue;
    const cv::Point c((cell->x() * scale) + scale / 2, ((decluttered.height - 1 - cell->y()) * scale) + scale / 2);
    cv::line(image, c - cv::Point(arm, arm), c + cv::Point(arm, arm), cv::Scalar(0, 0, 220), std::max(1, arm / 4));
    cv::line(image, c - cv::Point(arm, -arm), c + cv::Point(arm, -arm), cv::Scalar(0, 0, 220), std::max(1, arm / 4));
  }
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the image");
}

}  // namespace semmap::storage
