#include "semmap/report/report_outputs.hpp"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "semmap/core/format.hpp"
#include "semmap/flow/cliff_render.hpp"
#include "semmap/occupancy/occupancy_render.hpp"
#include "semmap/storage/storage_render.hpp"

namespace semmap::report {
namespace {

constexpr int kMaxPixels = 3000;

// Pick-slots as green rectangles over the grid (free white, occupied black, unknown grey), north up.
void write_slots_png(const std::string& path, const OccupancyGrid& grid, const std::vector<PickSlot>& slots) {
  if (grid.width <= 0 || grid.height <= 0) throw std::invalid_argument(path + ": empty map");
  const int scale = std::max(1, std::min(4, kMaxPixels / std::max(grid.width, grid.height)));
  cv::Mat image(grid.height * scale, grid.width * scale, CV_8UC3);
  for (int y = 0; y < grid.height; ++y) {
    for (int x = 0; x < grid.width; ++x) {
      const std::int8_t cell = grid.at(x, y);
      const unsigned char grey = cell == OccupancyGrid::kUnknown ? 160 : (cell >= 65 ? 0 : 255);
      const cv::Rect pixels(x * scale, (grid.height - 1 - y) * scale, scale, scale);
      image(pixels).setTo(cv::Scalar(grey, grey, grey));
    }
  }
  // Map frame to pixel: through the grid's origin pose, y flipped.
  const double c = std::cos(grid.origin_yaw_rad), s = std::sin(grid.origin_yaw_rad);
  const auto to_pixel = [&](const Eigen::Vector2d& p_map) {
    const double dx = p_map.x() - grid.origin_x_m, dy = p_map.y() - grid.origin_y_m;
    const double u = (c * dx + s * dy) / grid.resolution_m, v = (-s * dx + c * dy) / grid.resolution_m;
    return cv::Point(static_cast<int>(std::lround(u * scale)), static_cast<int>(std::lround((grid.height - v) * scale)));
  };
  for (const PickSlot& slot : slots) {
    const Eigen::Vector2d along(std::cos(slot.yaw_rad), std::sin(slot.yaw_rad));
    const Eigen::Vector2d across(-along.y(), along.x());
    const Eigen::Vector2d centre = slot.center_m.head<2>();
    std::vector<cv::Point> corners;
    for (const auto& [a, b] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
      corners.push_back(to_pixel(centre + 0.5 * a * slot.along_m * along + 0.5 * b * slot.depth_m * across));
    }
    const cv::Scalar colour = slot.in_production ? cv::Scalar(0, 170, 0) : cv::Scalar(0, 140, 255);
    cv::polylines(image, corners, true, colour, std::max(1, scale / 2), cv::LINE_AA);
  }
  if (!cv::imwrite(path, image)) throw std::runtime_error("cannot write " + path);
}

// `significant` digits: "0.981", "95.7".
std::string rounded(double value, int significant) {
  std::ostringstream out;
  out.precision(significant);
  out << value;
  return out.str();
}

std::string percent(double share) { return rounded(100.0 * share, 3) + " %"; }

}  // namespace

std::vector<std::string> write_layer_images(const std::string& dir, const SemanticMap& map) {
  std::filesystem::create_directories(dir);
  std::vector<std::string> images;
  const auto add = [&](const std::string& name) {
    images.push_back(dir + "/" + name);
    return images.back();
  };
  if (map.occupancy) occupancy::write_occupancy_png(add("occupancy.png"), *map.occupancy, map.keyframe_poses, kMaxPixels);
  if (map.decluttered) {
    if (map.occupancy) {
      occupancy::write_comparison_png(add("decluttered.png"), *map.decluttered, *map.occupancy, kMaxPixels);
    } else {
      occupancy::write_occupancy_png(add("decluttered.png"), *map.decluttered, {}, kMaxPixels);
    }
  }
  const std::optional<OccupancyGrid>& floor_map = map.decluttered ? map.decluttered : map.occupancy;
  if (map.pick_slots && map.occupancy) write_slots_png(add("pick_slots.png"), *map.occupancy, *map.pick_slots);
  if (map.flow && (!map.flow->locations.empty() || floor_map)) {
    flow::CliffRenderOptions options;
    options.title = map.robot_id + ": people's flow";
    options.background = floor_map;
    if (floor_map) {
      // The whole map in at most kMaxPixels, but no finer than the flow render's default.
      const double extent_m = std::max(floor_map->width, floor_map->height) * floor_map->resolution_m;
      options.pixels_per_m = std::min(options.pixels_per_m, kMaxPixels / std::max(extent_m, 1.0));
    }
    flow::write_cliff_png(add("flow.png"), *map.flow, options);
  }
  if (map.storage && floor_map && floor_map->width == map.storage->grid.width &&
      floor_map->height == map.storage->grid.height) {
    storage::write_storage_png(add("storage.png"), *floor_map, *map.storage, kMaxPixels);
  }
  return images;
}

std::vector<std::string> summary_lines(const SemanticMap& map, const std::optional<TruthScores>& scores) {
  std::vector<std::string> lines;
  const auto line = [&](const std::string& layer, const std::string& text) {
    std::string padded = layer;
    padded.resize(std::max<std::size_t>(padded.size(), 13), ' ');
    lines.push_back(padded + text);
  };
  const std::string none = "nothing published";
  line("poses", std::to_string(map.keyframe_poses.size()) + " keyframes");
  if (map.occupancy) {
    std::size_t occupied = 0, free = 0;
    for (std::int8_t cell : map.occupancy->cells) {
      occupied += cell >= 65;
      free += cell >= 0 && cell < 65;
    }
    line("occupancy", std::to_string(map.occupancy->width) + " x " + std::to_string(map.occupancy->height) +
                          " cells of " + format_number(map.occupancy->resolution_m) + " m, " + std::to_string(free) +
                          " free, " + std::to_string(occupied) + " occupied (v" +
                          std::to_string(map.occupancy_version) + ")");
  } else {
    line("occupancy", none);
  }
  if (map.decluttered) {
    std::string text = "decluttered map";
    if (scores && scores->declutter) {
      text += "; structure kept " + percent(scores->declutter->structure_kept_share()) + ", clutter removed " +
              percent(scores->declutter->clutter_removed_share());
    }
    line("declutter", text);
  } else {
    line("declutter", none);
  }
  if (map.pick_slots) {
    std::set<std::string> racks;
    for (const PickSlot& slot : *map.pick_slots) racks.insert(slot.rack);
    std::string text = std::to_string(map.pick_slots->size()) + " slots, " + std::to_string(racks.size()) + " racks";
    const auto score_text = [](const shelves::SlotEvaluation& e) {
      return "F1 " + rounded(e.f1, 3) + " (P " + rounded(e.precision, 3) + ", R " + rounded(e.recall, 3) + "; TP " +
             std::to_string(e.true_positives) + ", FP " + std::to_string(e.false_positives) + ", FN " +
             std::to_string(e.false_negatives) + ")";
    };
    if (scores && scores->pick_slots_seen) {
      text += "; of the " + std::to_string(scores->seen_truth_slots) + " true slots the map has seen: " +
              score_text(*scores->pick_slots_seen);
    }
    if (scores && scores->pick_slots) text += "; of all: " + score_text(*scores->pick_slots);
    line("pick-slots", text);
  } else {
    line("pick-slots", none);
  }
  if (map.flow) {
    std::string text = std::to_string(map.flow->locations.size()) + " locations, " +
                       std::to_string(map.flow->component_count()) + " motion components";
    if (scores && scores->flow) {
      text += "; along the world's people flows (30 deg, either way): " + percent(scores->flow->share()) + " of the " +
              std::to_string(scores->flow->on_flows) + " locations within 1 m of one";
    }
    line("flow", text);
  } else {
    line("flow", none);
  }
  if (map.storage) {
    std::string text = std::to_string(map.storage->regions.size()) + " regions, " +
                       rounded(map.storage->storage_area_m2, 5) + " m2" +
                       (map.storage->used_flow ? "" : " (no flow used)");
    if (scores && scores->storage && scores->storage->storage_cells > 0) {
      const auto& e = *scores->storage;
      text += "; on racks or walls " + std::to_string(e.on_structure) + " of " + std::to_string(e.storage_cells) +
              " cells, truly free " + percent(e.free_and_quiet_share());
    }
    if (scores && scores->storage_blocking) {
      const auto& b = *scores->storage_blocking;
      text += "; within 1 m of the robots' path " + rounded(b.near_path_m2, 3) + " m2, floor cut off " +
              rounded(b.reachability.cut_off_m2, 3) + " m2";
    }
    line("storage", text);
  } else {
    line("storage", none);
  }
  if (map.places) {
    std::string sizes;
    for (std::uint32_t size : map.places->category_sizes) sizes += (sizes.empty() ? "" : ", ") + std::to_string(size);
    std::string text = std::to_string(map.places->scans) + " scans in " +
                       std::to_string(map.places->category_sizes.size()) + " categories (" + sizes + ") at delta " +
                       format_number(map.places->delta);
    if (scores && scores->places) {
      const auto& a = *scores->places;
      // One label or one category: the Rand index is 1 or 0 by convention, not a score.
      const auto ari = [&](int labels, double value) {
        return labels < 2 || a.categories < 2 ? std::string("n/a") : rounded(value, 3);
      };
      text += "; ARI against the aisle labels (" + std::to_string(a.aisle_labels) + ") " + ari(a.aisle_labels, a.ari_aisle) +
              ", the regions (" + std::to_string(a.region_labels) + ") " + ari(a.region_labels, a.ari_region) + ", over " +
              std::to_string(a.scored) + " scans placed (" + std::to_string(a.categories) + " categories)";
      if (a.unplaced > 0) text += " (" + std::to_string(a.unplaced) + " not: no keyframe at their stamp)";
    }
    line("places", text);
  } else {
    line("places", none);
  }
  return lines;
}

std::string summary_json(const SemanticMap& map, const std::optional<TruthScores>& scores,
                         const std::vector<std::string>& images) {
  nlohmann::ordered_json j;
  j["robot_id"] = map.robot_id;
  auto& layers = j["layers"];
  layers["keyframes"] = map.keyframe_poses.size();
  if (map.occupancy) {
    layers["occupancy"] = {{"width", map.occupancy->width},
                           {"height", map.occupancy->height},
                           {"resolution_m", map.occupancy->resolution_m},
                           {"version", map.occupancy_version}};
  }
  if (map.decluttered) layers["decluttered"] = {{"input_version", map.decluttered_input_version}};
  if (map.pick_slots) layers["pick_slots"] = {{"slots", map.pick_slots->size()}};
  if (map.flow) {
    layers["flow"] = {{"locations", map.flow->locations.size()}, {"components", map.flow->component_count()}};
  }
  if (map.storage) {
    layers["storage"] = {{"regions", map.storage->regions.size()},
                         {"area_m2", map.storage->storage_area_m2},
                         {"used_flow", map.storage->used_flow}};
  }
  if (map.places) {
    layers["places"] = {{"scans", map.places->scans},
                        {"delta", map.places->delta},
                        {"category_sizes", map.places->category_sizes}};
  }
  if (scores) {
    auto& s = j["scores"];
    s = nlohmann::ordered_json::object();
    const auto slot_scores = [](const shelves::SlotEvaluation& e) {
      return nlohmann::ordered_json{{"f1", e.f1},
                                    {"precision", e.precision},
                                    {"recall", e.recall},
                                    {"true_positives", e.true_positives},
                                    {"false_positives", e.false_positives},
                                    {"false_negatives", e.false_negatives}};
    };
    if (scores->pick_slots) s["pick_slots"] = slot_scores(*scores->pick_slots);
    if (scores->pick_slots_seen) {
      s["pick_slots_seen"] = slot_scores(*scores->pick_slots_seen);
      s["pick_slots_seen"]["truth_slots"] = scores->seen_truth_slots;
    }
    if (scores->declutter) {
      const auto& e = *scores->declutter;
      s["declutter"] = {{"structure_kept", e.structure_kept_share()},
                        {"clutter_removed", e.clutter_removed_share()},
                        {"rack_goods_removed", e.goods_removed_share()}};
    }
    if (scores->storage) {
      const auto& e = *scores->storage;
      s["storage"] = {{"cells", e.storage_cells},
                      {"on_structure", e.on_structure},
                      {"on_clutter", e.on_clutter},
                      {"free_share", e.free_and_quiet_share()}};
      if (scores->storage_blocking) {
        const auto& b = *scores->storage_blocking;
        s["storage"]["near_path_m2"] = b.near_path_m2;
        s["storage"]["reachable_m2"] = b.reachability.reachable_before_m2;
        s["storage"]["reachable_with_storage_m2"] = b.reachability.reachable_after_m2;
        s["storage"]["cut_off_m2"] = b.reachability.cut_off_m2;
      }
    }
    if (scores->flow) {
      s["flow"] = {{"locations_on_flows", scores->flow->on_flows},
                   {"along_flows", scores->flow->along},
                   {"along_share", scores->flow->share()}};
    }
    if (scores->places) {
      const auto& a = *scores->places;
      s["places"] = {{"scans_scored", a.scored},        {"scans_unplaced", a.unplaced},
                     {"categories", a.categories},      {"aisle_labels", a.aisle_labels},
                     {"ari_aisle", a.ari_aisle},        {"region_labels", a.region_labels},
                     {"ari_region", a.ari_region}};
    }
  }
  j["images"] = images;
  return j.dump(1) + "\n";
}

}  // namespace semmap::report
