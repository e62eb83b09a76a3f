#include "semmap/flow/cliff_render.hpp"

#include <algorithm>
#include <cmath>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>
#include <stdexcept>

namespace semmap::flow {
namespace {

constexpr int kLegendWidthPx = 260;

// Heading colour: hue around the circle (BGR).
cv::Scalar heading_colour(double heading_rad) {
  double turn = std::fmod(heading_rad / (2.0 * M_PI), 1.0);
  if (turn < 0.0) turn += 1.0;
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(static_cast<int>(turn * 180.0) % 180, 230, 210)), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {static_cast<double>(c[0]), static_cast<double>(c[1]), static_cast<double>(c[2])};
}

struct Frame {
  double min_x, max_y, ppm;
  cv::Point2d px(double x, double y) const { return {(x - min_x) * ppm, (max_y - y) * ppm}; }
};

void draw_arrow(cv::Mat& image, cv::Point2d from, cv::Point2d to, const cv::Scalar& colour, int width, double alpha) {
  cv::Mat layer = image.clone();
  cv::arrowedLine(layer, from, to, colour, width, cv::LINE_AA, 0, 0.3);
  cv::addWeighted(layer, alpha, image, 1.0 - alpha, 0.0, image);
}

}  // namespace

void write_cliff_png(const std::string& path, const CliffMap& map, const CliffRenderOptions& options) {
  if (map.locations.empty() && !options.background) throw std::invalid_argument("write_cliff_png: the map has no locations");
  const double grid = map.grid_m > 0.0 ? map.grid_m : 1.0;
  double min_x = 1e300, max_x = -1e300, min_y = 1e300, max_y = -1e300;
  for (const CliffLocation& l : map.locations) {
    min_x = std::min(min_x, l.position_m.x() - grid);
    max_x = std::max(max_x, l.position_m.x() + grid);
    min_y = std::min(min_y, l.position_m.y() - grid);
    max_y = std::max(max_y, l.position_m.y() + grid);
  }
  if (options.background) {
    const OccupancyGrid& bg = *options.background;
    min_x = std::min(min_x, bg.origin_x_m);
    min_y = std::min(min_y, bg.origin_y_m);
    max_x = std::max(max_x, bg.origin_x_m + bg.width * bg.resolution_m);
    max_y = std::max(max_y, bg.origin_y_m + bg.height * bg.resolution_m);
  }
  const double ppm = options.pixels_per_m;
  const int width = static_cast<int>(std::ceil((max_x - min_x) * ppm));
  const int height = std::max(static_cast<int>(std::ceil((max_y - min_y) * ppm)), 330);
  if (width <= 0 || width > 20000 || height > 20000) throw std::invalid_argument("write_cliff_png: image size out of range");
  cv::Mat image(height, width + kLegendWidthPx, CV_8UC3, cv::Scalar(255, 255, 255));
  const Frame frame{min_x, max_y, ppm};

  if (options.background) {
    const OccupancyGrid& bg = *options.background;
    for (int cy = 0; cy < bg.height; ++cy) {
      for (int cx = 0; cx < bg.width; ++cx) {
        const std::int8_t v = bg.at(cx, cy);
        const int grey = v == OccupancyGrid::kUnknown ? 205 : (v >= 50 ? 60 : 255);
        if (grey == 255) continue;
        const cv::Point2d a = frame.px(bg.origin_x_m + cx * bg.resolution_m, bg.origin_y_m + (cy + 1) * bg.resolution_m);
        const cv::Point2d b = frame.px(bg.origin_x_m + (cx + 1) * bg.resolution_m, bg.origin_y_m + cy * bg.resolution_m);
        cv::rectangle(image, cv::Point(static_cast<int>(a.x), static_cast<int>(a.y)),
                      cv::Point(static_cast<int>(b.x), static_cast<int>(b.y)), cv::Scalar(grey, grey, grey), cv::FILLED);
      }
    }
  }
  // Cells: blue-grey, darker with p.
  for (const CliffLocation& l : map.locations) {
    const cv::Point2d a = frame.px(l.position_m.x() - grid / 2, l.position_m.y() + grid / 2);
    const cv::Point2d b = frame.px(l.position_m.x() + grid / 2, l.position_m.y() - grid / 2);
    const double shade = 1.0 - 0.35 * std::clamp(l.p, 0.0, 1.0);
    cv::Mat roi = image(cv::Rect(cv::Point(static_cast<int>(a.x), static_cast<int>(a.y)),
                                 cv::Point(static_cast<int>(b.x), static_cast<int>(b.y))) &
                        cv::Rect(0, 0, width, height));
    roi = roi.mul(cv::Scalar(shade, shade * 0.97 + 0.03, shade * 0.9 + 0.1));
  }
  const double length_per_mps = options.arrow_m_per_mps > 0.0 ? options.arrow_m_per_mps : 0.9 * grid;
  for (const CliffLocation& l : map.locations) {
    for (auto it = l.components.rbegin(); it != l.components.rend(); ++it) {  // strongest on top
      const double strength = std::clamp(it->weight * l.p, 0.0, 1.0);
      const double len = it->speed_mps * length_per_mps;
      const cv::Point2d from = frame.px(l.position_m.x(), l.position_m.y());
      const cv::Point2d to = frame.px(l.position_m.x() + len * std::cos(it->heading_rad),
                                      l.position_m.y() + len * std::sin(it->heading_rad));
      draw_arrow(image, from, to, heading_colour(it->heading_rad), 1 + static_cast<int>(std::lround(3.0 * strength)),
                 0.25 + 0.75 * strength);
    }
  }
  // Legend.
  const int lx = width + 15;
  cv::line(image, cv::Point(width, 0), cv::Point(width, height), cv::Scalar(180, 180, 180), 1);
  int y = 22;
  if (!options.title.empty()) {
    cv::putText(image, options.title, cv::Point(lx, y), cv::FONT_HERSHEY_SIMPLEX, 0.5, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    y += 22;
  }
  cv::putText(image, "heading (colour):", cv::Point(lx, y), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  const cv::Point centre(lx + 60, y + 65);
  for (int deg = 0; deg < 360; deg += 45) {
    const double a = deg * M_PI / 180.0;
    const cv::Point tip(centre.x + static_cast<int>(45 * std::cos(a)), centre.y - static_cast<int>(45 * std::sin(a)));
    cv::arrowedLine(image, centre, tip, heading_colour(a), 3, cv::LINE_AA, 0, 0.25);
  }
  cv::putText(image, "+x", cv::Point(centre.x + 50, centre.y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  cv::putText(image, "+y", cv::Point(centre.x - 8, centre.y - 50), cv::FONT_HERSHEY_SIMPLEX, 0.4, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  y += 140;
  const int scale_px = static_cast<int>(std::lround(length_per_mps * ppm));
  cv::arrowedLine(image, cv::Point(lx, y), cv::Point(lx + scale_px, y), cv::Scalar(0, 0, 0), 2, cv::LINE_AA, 0, 0.3);
  cv::putText(image, "1 m/s", cv::Point(lx + scale_px + 8, y + 5), cv::FONT_HERSHEY_SIMPLEX, 0.45, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  y += 25;
  for (const char* line : {"width, opacity ~ weight x p", "cell shade ~ p (intensity)"}) {
    cv::putText(image, line, cv::Point(lx, y), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
    y += 20;
  }
  cv::putText(image, "grid " + std::to_string(grid).substr(0, 4) + " m, " + std::to_string(map.locations.size()) + " locations",
              cv::Point(lx, y), cv::FONT_HERSHEY_SIMPLEX, 0.42, cv::Scalar(0, 0, 0), 1, cv::LINE_AA);
  if (!cv::imwrite(path, image)) throw std::runtime_error(path + ": cannot write the image");
}

}  // namespace semmap::flow
