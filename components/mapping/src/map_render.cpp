#include "semmap/mapping/map_render.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace semmap::mapping {

void write_map_png(const std::string& path, const PointCloud& map, const Trajectory& trajectory,
                   const Trajectory& keyframes, const std::vector<LoopLine>& loop_closures,
                   const MapRenderOptions& options) {
  Eigen::Vector2d lo = Eigen::Vector2d::Constant(INFINITY), hi = Eigen::Vector2d::Constant(-INFINITY);
  std::vector<float> heights;
  for (const auto& p : map.points) {
    if (!p.allFinite()) continue;
    lo = lo.cwiseMin(p.head<2>().cast<double>());
    hi = hi.cwiseMax(p.head<2>().cast<double>());
    heights.push_back(p.z());
  }
  for (const auto& pose : trajectory) {
    lo = lo.cwiseMin(pose.T_frame_body.translation().head<2>());
    hi = hi.cwiseMax(pose.T_frame_body.translation().head<2>());
  }
  if (!lo.allFinite()) throw std::invalid_argument("map image: no points and no poses to draw");
  lo.array() -= options.margin_m;
  hi.array() += options.margin_m;
  double ppm = options.pixels_per_m;
  const double extent = std::max(hi.x() - lo.x(), hi.y() - lo.y());
  if (extent * ppm > options.max_pixels) ppm = options.max_pixels / extent;
  const int width = std::max(1, static_cast<int>(std::ceil((hi.x() - lo.x()) * ppm)));
  const int height = std::max(1, static_cast<int>(std::ceil((hi.y() - lo.y()) * ppm)));
  const auto pixel = [&](const Eigen::Vector3d& p) {
    return cv::Point(static_cast<int>((p.x() - lo.x()) * ppm), height - 1 - static_cast<int>((p.y() - lo.y()) * ppm));
  };

  // Floor removal only for a map with height to it (2D laser maps are flat).
  float floor_cut = -INFINITY;
  if (!heights.empty()) {
    auto nth = heights.begin() + static_cast<std::ptrdiff_t>(heights.size() / 50);
    std::nth_element(heights.begin(), nth, heights.end());
    const float low = *nth;
    const float top = *std::max_element(heights.begin(), heights.end());
    if (top - low > 2 * options.floor_clearance_m) floor_cut = low + static_cast<float>(options.floor_clearance_m);
  }
  cv::Mat counts(height, width, CV_32F, cv::Scalar(0));
  for (const auto& p : map.points) {
    if (!p.allFinite() || p.z() <= floor_cut) continue;
    const cv::Point q = pixel(p.cast<double>());
    if (q.x >= 0 && q.y >= 0 && q.x < width && q.y < height) counts.at<float>(q) += 1.0f;
  }
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  for (int r = 0; r < height; ++r) {
    for (int c = 0; c < width; ++c) {
      const float n = counts.at<float>(r, c);
      if (n <= 0) continue;
      const int grey = std::clamp(200 - static_cast<int>(60.0 * std::log2(1.0 + n)), 0, 200);
      image.at<cv::Vec3b>(r, c) = cv::Vec3b(static_cast<uchar>(grey), static_cast<uchar>(grey), static_cast<uchar>(grey));
    }
  }
  for (std::size_t i = 1; i < trajectory.size(); ++i) {
    cv::line(image, pixel(trajectory[i - 1].T_frame_body.translation()), pixel(trajectory[i].T_frame_body.translation()),
             cv::Scalar(200, 90, 0), 1, cv::LINE_AA);
  }
  for (const auto& k : keyframes) cv::circle(image, pixel(k.T_frame_body.translation()), 2, cv::Scalar(160, 60, 0), cv::FILLED);
  for (const auto& l : loop_closures) cv::line(image, pixel(l.a), pixel(l.b), cv::Scalar(0, 0, 220), 1, cv::LINE_AA);
  bool written = false;
  try {
    written = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw std::runtime_error(path + ": cannot write the map image");
}

}  // namespace semmap::mapping
