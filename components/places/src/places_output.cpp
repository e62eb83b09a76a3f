#include "semmap/places/places_output.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

namespace semmap::places {

namespace {

// places.json with each scan's identity fields given by `scan_fields(i)`.
template <class ScanFields>
std::string places_json_with(const PlaceCategories& categories, std::size_t scan_count, const PlaceDescriptorOptions& descriptor,
                             const ScanFields& scan_fields) {
  if (scan_count != categories.category_of_scan.size()) {
    throw std::invalid_argument("places_json: " + std::to_string(scan_count) + " scan names for " +
                                std::to_string(categories.category_of_scan.size()) + " scans");
  }
  nlohmann::ordered_json out;
  out["delta"] = categories.delta;
  // Every descriptor option, so that a places.json says how its descriptors were made.
  const NdtHistogramOptions& options = descriptor.ndt;
  out["descriptor"] = {{"kind", descriptor_kind_name(descriptor.kind)},
                       {"cell_m", options.cell_m},
                       {"min_points_per_cell", options.min_points_per_cell},
                       {"linear_ratio", options.linear_ratio},
                       {"planar_ratio", options.planar_ratio},
                       {"planar_azimuth_bins", options.planar_azimuth_bins},
                       {"planar_elevation_rings", options.planar_elevation_rings},
                       {"cap_elevation_deg", options.cap_elevation_deg},
                       {"spherical_bins", options.spherical_bins},
                       {"range_limits_m", options.range_limits_m},
                       {"perpendicular_tie_ratio", options.perpendicular_tie_ratio},
                       {"bins", descriptor.size()}};
  if (descriptor.kind == PlaceDescriptorKind::kNdtHistogramOpenness) {
    const OpennessOptions& o = descriptor.openness;
    out["descriptor"]["openness"] = {{"weight", descriptor.openness_weight},
                                     {"azimuth_sectors", o.azimuth_sectors},
                                     {"band_below_m", o.band_below_m},
                                     {"band_above_m", o.band_above_m},
                                     {"min_range_m", o.min_range_m},
                                     {"range_edges_m", o.range_edges_m}};
  }
  out["category_count"] = categories.category_count();
  nlohmann::ordered_json sizes = nlohmann::ordered_json::array();
  for (int leaf : categories.leaf_of_category) sizes.push_back(categories.nodes[static_cast<std::size_t>(leaf)].scans.size());
  out["category_sizes"] = sizes;
  out["scans"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < scan_count; ++i) {
    nlohmann::ordered_json scan = scan_fields(i);
    scan["category"] = categories.category_of_scan[i];
    scan["path"] = categories.path_of_scan[i];
    out["scans"].push_back(std::move(scan));
  }
  out["nodes"] = nlohmann::ordered_json::array();
  for (std::size_t i = 0; i < categories.nodes.size(); ++i) {
    const PlaceNode& n = categories.nodes[i];
    out["nodes"].push_back({{"id", i},
                            {"parent", n.parent},
                            {"children", n.children},
                            {"size", n.scans.size()},
                            {"split_distance", n.split_distance},
                            {"spread", n.spread},
                            {"category", n.category}});
  }
  return out.dump(1);
}

}  // namespace

std::string places_json(const PlaceCategories& categories, const std::vector<std::string>& scan_files,
                        const PlaceDescriptorOptions& options) {
  return places_json_with(categories, scan_files.size(), options,
                          [&](std::size_t i) { return nlohmann::ordered_json{{"file", scan_files[i]}}; });
}

std::string places_json(const PlaceCategories& categories, const std::vector<ScanStamp>& scans,
                        const PlaceDescriptorOptions& options) {
  return places_json_with(categories, scans.size(), options, [&](std::size_t i) {
    return nlohmann::ordered_json{{"seq", scans[i].seq}, {"stamp_ns", scans[i].stamp_ns}};
  });
}

Eigen::Vector3i category_colour_bgr(int category) {
  // Golden-angle hues: neighbouring categories get well separated colours.
  const double hue = std::fmod(category * 137.508, 360.0) / 2.0;  // OpenCV hue in [0, 180)
  cv::Mat hsv(1, 1, CV_8UC3, cv::Scalar(hue, 220, 200 + 25 * (category % 2))), bgr;
  cv::cvtColor(hsv, bgr, cv::COLOR_HSV2BGR);
  const cv::Vec3b c = bgr.at<cv::Vec3b>(0, 0);
  return {c[0], c[1], c[2]};
}

namespace {

cv::Scalar colour(int category) {
  const Eigen::Vector3i c = category_colour_bgr(category);
  return cv::Scalar(c.x(), c.y(), c.z());
}

void write_or_throw(const std::string& path, const cv::Mat& image) {
  bool ok = false;
  try {
    ok = cv::imwrite(path, image);
  } catch (const cv::Exception&) {
    ok = false;
  }
  if (!ok) throw std::runtime_error(path + ": cannot write the image");
}

}  // namespace

void write_dendrogram_png(const std::string& path, const PlaceCategories& categories, int width_px) {
  const int leaves = std::max(1, categories.category_count());
  const int slot_px = std::max(1, std::min(90, (width_px - 40) / leaves));
  const int width = std::max(440, slot_px * leaves + 40);  // room for the caption
  const int height = 600, top = 30, bottom = height - 80;
  cv::Mat image(height, width, CV_8UC3, cv::Scalar(255, 255, 255));
  if (categories.nodes.empty()) {
    cv::putText(image, "no scans", {20, height / 2}, cv::FONT_HERSHEY_SIMPLEX, 0.8, cv::Scalar(0, 0, 0), 2);
    write_or_throw(path, image);
    return;
  }
  double max_split = 0.0;
  for (const PlaceNode& n : categories.nodes) {
    if (!n.children.empty()) max_split = std::max(max_split, n.split_distance);
  }
  if (!(max_split > 0.0)) max_split = 1.0;
  const auto y_of = [&](const PlaceNode& n) {
    if (n.children.empty()) return bottom;
    return bottom - static_cast<int>(std::lround((bottom - top) * n.split_distance / max_split));
  };
  // x of each node: leaves in category order, internal nodes midway between their children.
  std::vector<int> x(categories.nodes.size(), 0);
  for (std::size_t i = categories.nodes.size(); i-- > 0;) {  // children have larger ids than parents
    const PlaceNode& n = categories.nodes[i];
    x[i] = n.children.empty() ? 20 + slot_px * n.category + slot_px / 2
                              : (x[static_cast<std::size_t>(n.children[0])] + x[static_cast<std::size_t>(n.children[1])]) / 2;
  }
  const cv::Scalar ink(40, 40, 40);
  for (std::size_t i = 0; i < categories.nodes.size(); ++i) {
    const PlaceNode& n = categories.nodes[i];
    if (n.children.empty()) continue;
    const int y = y_of(n);
    for (int c : n.children) {
      const auto ci = static_cast<std::size_t>(c);
      cv::line(image, {x[ci], y}, {x[ci], y_of(categories.nodes[ci])}, ink, 1, cv::LINE_AA);
    }
    cv::line(image, {x[static_cast<std::size_t>(n.children[0])], y}, {x[static_cast<std::size_t>(n.children[1])], y}, ink, 1,
             cv::LINE_AA);
  }
  const double font = std::clamp(slot_px / 110.0, 0.25, 0.5);
  for (int c = 0; c < categories.category_count(); ++c) {
    const auto leaf = static_cast<std::size_t>(categories.leaf_of_category[static_cast<std::size_t>(c)]);
    const int radius = std::max(2, std::min(10, slot_px / 3));
    cv::circle(image, {x[leaf], bottom}, radius, colour(c), cv::FILLED, cv::LINE_AA);
    if (slot_px >= 18) {
      cv::putText(image, "C" + std::to_string(c), {x[leaf] - std::min(slot_px, 60) / 2 + 2, bottom + 28}, cv::FONT_HERSHEY_SIMPLEX, font,
                  ink, 1, cv::LINE_AA);
      cv::putText(image, "(" + std::to_string(categories.nodes[leaf].scans.size()) + ")",
                  {x[leaf] - std::min(slot_px, 60) / 2 + 2, bottom + 48}, cv::FONT_HERSHEY_SIMPLEX, font, ink, 1, cv::LINE_AA);
    }
  }
  char caption[160];
  std::snprintf(caption, sizeof caption, "%d categories at delta %.3g; top split %.3g", categories.category_count(),
                categories.delta, max_split);
  cv::putText(image, caption, {10, 20}, cv::FONT_HERSHEY_SIMPLEX, 0.5, ink, 1, cv::LINE_AA);
  write_or_throw(path, image);
}

void write_positions_png(const std::string& path, const PlaceCategories& categories,
                         const std::vector<std::optional<Eigen::Vector2d>>& positions_m, int size_px,
                         const OccupancyGrid* map) {
  if (positions_m.size() != categories.category_of_scan.size()) {
    throw std::invalid_argument("write_positions_png: " + std::to_string(positions_m.size()) + " positions for " +
                                std::to_string(categories.category_of_scan.size()) + " scans");
  }
  const bool with_map = map != nullptr && map->width > 0 && map->height > 0;
  // Positions in the drawing frame: the map's grid frame (its origin and yaw removed) with a map.
  const double c = with_map ? std::cos(map->origin_yaw_rad) : 1.0, s = with_map ? std::sin(map->origin_yaw_rad) : 0.0;
  const auto to_frame = [&](const Eigen::Vector2d& p) {
    if (!with_map) return p;
    const Eigen::Vector2d d(p.x() - map->origin_x_m, p.y() - map->origin_y_m);
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  Eigen::Vector2d lo(1e300, 1e300), hi(-1e300, -1e300);
  if (with_map) {
    lo = Eigen::Vector2d::Zero();
    hi = Eigen::Vector2d(map->width * map->resolution_m, map->height * map->resolution_m);
  } else {
    for (const auto& p : positions_m) {
      if (!p) continue;
      lo = lo.cwiseMin(*p);
      hi = hi.cwiseMax(*p);
    }
  }
  const int margin = 20;
  cv::Mat image;
  if (!(hi.x() >= lo.x())) {
    image = cv::Mat(200, 400, CV_8UC3, cv::Scalar(255, 255, 255));
    cv::putText(image, "no scan has a pose", {20, 100}, cv::FONT_HERSHEY_SIMPLEX, 0.6, cv::Scalar(0, 0, 0), 1);
    write_or_throw(path, image);
    return;
  }
  const Eigen::Vector2d extent = (hi - lo).cwiseMax(1.0);
  const double scale = (size_px - 2 * margin) / std::max(extent.x(), extent.y());
  const int w = static_cast<int>(extent.x() * scale) + 2 * margin, h = static_cast<int>(extent.y() * scale) + 2 * margin;
  image = cv::Mat(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  if (with_map) {
    cv::Mat grid(map->height, map->width, CV_8UC3);
    for (int y = 0; y < map->height; ++y) {
      for (int x = 0; x < map->width; ++x) {
        const std::int8_t v = map->at(x, y);
        const unsigned char g = v == OccupancyGrid::kUnknown ? 215 : v >= 50 ? 90 : 250;
        grid.at<cv::Vec3b>(map->height - 1 - y, x) = cv::Vec3b(g, g, g);  // row 0 of the image: the highest y
      }
    }
    cv::Mat scaled;
    cv::resize(grid, scaled, cv::Size(w - 2 * margin, h - 2 * margin), 0, 0, cv::INTER_AREA);
    scaled.copyTo(image(cv::Rect(margin, margin, scaled.cols, scaled.rows)));
  }
  for (std::size_t i = 0; i < positions_m.size(); ++i) {
    if (!positions_m[i]) continue;
    const Eigen::Vector2d q = (to_frame(*positions_m[i]) - lo) * scale;
    const cv::Point px(margin + static_cast<int>(q.x()), h - margin - static_cast<int>(q.y()));
    cv::circle(image, px, 4, colour(categories.category_of_scan[i]), cv::FILLED, cv::LINE_AA);
  }
  write_or_throw(path, image);
}

}  // namespace semmap::places
