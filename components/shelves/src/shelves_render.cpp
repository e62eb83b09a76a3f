#include "semmap/shelves/shelves_render.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

#include <Eigen/Geometry>
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace semmap::shelves {
namespace {

cv::Scalar rack_colour(std::size_t k) {  // BGR, distinct on white
  static const cv::Scalar kColours[] = {{180, 119, 31}, {14, 127, 255}, {44, 160, 44}, {40, 39, 214},
                                        {189, 103, 148}, {75, 86, 140}, {194, 119, 227}, {34, 189, 188},
                                        {207, 190, 23}};
  return kColours[k % (sizeof(kColours) / sizeof(kColours[0]))];
}

}  // namespace

void write_shelves_png(const std::string& path, const ShelfDetection& d, const std::vector<PickSlot>& slots,
                       int max_pixels) {
  Eigen::AlignedBox2d box;
  for (const auto& c : d.band_cells_m) box.extend(c.cast<double>());
  for (const auto& s : slots) {
    for (const auto& p : pick_slot_footprint_m(s)) box.extend(p);
  }
  if (box.isEmpty()) box.extend(Eigen::Vector2d(0, 0)).extend(Eigen::Vector2d(10, 10));
  box.min() -= Eigen::Vector2d(1, 1);
  box.max() += Eigen::Vector2d(1, 1);
  const Eigen::Vector2d size = box.sizes();
  const double ppm = std::min(40.0, std::max(1.0, max_pixels / std::max(size.x(), size.y())));  // pixels per metre
  const cv::Size image_size(static_cast<int>(size.x() * ppm) + 1, static_cast<int>(size.y() * ppm) + 1);
  cv::Mat image(image_size, CV_8UC3, cv::Scalar(255, 255, 255));
  const auto pixel = [&](const Eigen::Vector2d& p) {
    return cv::Point(static_cast<int>((p.x() - box.min().x()) * ppm), static_cast<int>((box.max().y() - p.y()) * ppm));
  };
  const int cell_px = std::max(1, static_cast<int>(d.band_cell_m * ppm));
  for (const auto& c : d.band_cells_m) {
    const cv::Point p = pixel(c.cast<double>());
    cv::rectangle(image, p - cv::Point(cell_px / 2, cell_px / 2), p + cv::Point(cell_px / 2, cell_px / 2),
                  cv::Scalar(200, 200, 200), cv::FILLED);
  }
  const int dot = std::max(2, static_cast<int>(0.12 * ppm));
  for (const auto& p : d.other_poles_m) cv::circle(image, pixel(p), dot, cv::Scalar(90, 90, 90), cv::FILLED, cv::LINE_AA);
  std::map<std::string, std::size_t> rack_index;
  for (std::size_t k = 0; k < d.racks.size(); ++k) {
    const RackDetection& rack = d.racks[k];
    rack_index[rack.name] = k;
    const Eigen::Vector2d u(std::cos(rack.yaw_rad), std::sin(rack.yaw_rad)), v(-u.y(), u.x());
    std::vector<cv::Point> corners;
    for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      corners.push_back(pixel(rack.center_m + u * (a * rack.length_m / 2) + v * (b * rack.depth_m / 2)));
    }
    cv::polylines(image, corners, true, rack_colour(k), 1, cv::LINE_AA);
    for (const auto& p : rack.poles_m) cv::circle(image, pixel(p), dot, rack_colour(k), cv::FILLED, cv::LINE_AA);
    cv::putText(image, rack.name, pixel(rack.center_m + v * (rack.depth_m / 2 + 0.3)), cv::FONT_HERSHEY_SIMPLEX,
                std::max(0.4, ppm / 40.0), rack_colour(k), 1, cv::LINE_AA);
  }
  for (const PickSlot& s : slots) {
    std::vector<cv::Point> corners;
    for (const auto& p : pick_slot_footprint_m(s)) corners.push_back(pixel(p));
    const auto it = rack_index.find(s.rack);
    const cv::Scalar colour = it == rack_index.end() ? cv::Scalar(0, 0, 0) : rack_colour(it->second);  // added by hand: black
    cv::polylines(image, corners, true, colour, std::max(1, static_cast<int>(ppm / 20)), cv::LINE_AA);
  }
  bool written = false;
  try {
    written = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    written = false;
  }
  if (!written) throw std::runtime_error(path + ": cannot write the shelves overlay image");
}

}  // namespace semmap::shelves
