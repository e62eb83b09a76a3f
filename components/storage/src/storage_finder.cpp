#include "semmap/storage/storage_finder.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <tuple>
#include <string>
#include <utility>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "grid_masks.hpp"
#include "semmap/storage/reachability.hpp"

namespace semmap::storage {

using detail::distance_to;

std::optional<OptionError> StorageOptions::Validate() const {
  if (auto e = require_positive("pallet_length_m", pallet_length_m)) return e;
  if (auto e = require_positive("pallet_width_m", pallet_width_m)) return e;
  if (auto e = require_non_negative("clearance_m", clearance_m)) return e;
  if (auto e = require_in_range("busy_share", busy_share, 0.0, 1.0)) return e;
  if (auto e = require_non_negative("slot_access_m", slot_access_m)) return e;
  if (auto e = require_non_negative("min_region_area_m2", min_region_area_m2)) return e;
  if (auto e = require_non_negative("open_floor_width_m", open_floor_width_m)) return e;
  if (auto e = require_non_negative("path_clearance_m", path_clearance_m)) return e;
  if (auto e = require_non_negative("robot_radius_m", robot_radius_m)) return e;
  if (auto e = require_non_negative("min_cut_off_area_m2", min_cut_off_area_m2)) return e;
  if (reachability_tile_m < 1.0) {
    return OptionError{"reachability_tile_m", "must be >= 1 m (got " + std::to_string(reachability_tile_m) + "): each tile is a full-map check"};
  }
  const std::pair<const char*, double> lengths[] = {{"pallet_length_m", pallet_length_m},
                                                    {"pallet_width_m", pallet_width_m},
                                                    {"clearance_m", clearance_m},
                                                    {"slot_access_m", slot_access_m},
                                                    {"min_region_area_m2", min_region_area_m2},
                                                    {"open_floor_width_m", open_floor_width_m},
                                                    {"path_clearance_m", path_clearance_m},
                                                    {"robot_radius_m", robot_radius_m},
                                                    {"min_cut_off_area_m2", min_cut_off_area_m2},
                                                    {"reachability_tile_m", reachability_tile_m}};
  for (const auto& [field, v] : lengths) {
    if (!std::isfinite(v)) return OptionError{field, "must be finite (got " + std::to_string(v) + ")"};
  }
  return std::nullopt;
}

FlowInput flow_input(const flow::CliffMap& cliff) {
  FlowInput input;
  input.cell_m = cliff.grid_m > 0 ? cliff.grid_m : 1.0;
  for (const flow::CliffLocation& l : cliff.locations) input.locations.push_back({l.position_m, l.p});
  return input;
}

double StorageOptions::pallet_half_diagonal_m() const { return 0.5 * std::hypot(pallet_length_m, pallet_width_m); }

namespace {

bool is_free(std::int8_t cell) { return cell >= 0 && cell < 65; }

// Calls visit(index) for every cell whose centre lies in the oriented rectangle (map frame).
template <class Visit>
void for_cells_in_rectangle(const OccupancyGrid& grid, const Eigen::Vector2d& center_m, double yaw_rad,
                            double half_along_m, double half_across_m, Visit&& visit) {
  const double c = std::cos(yaw_rad), s = std::sin(yaw_rad);
  // The grid may be rotated: scan the cells under the rectangle's bounding circle, in grid axes.
  const double gc = std::cos(grid.origin_yaw_rad), gs = std::sin(grid.origin_yaw_rad);
  const Eigen::Vector2d d = center_m - Eigen::Vector2d(grid.origin_x_m, grid.origin_y_m);
  const double gx = (gc * d.x() + gs * d.y()) / grid.resolution_m, gy = (-gs * d.x() + gc * d.y()) / grid.resolution_m;
  const double r_cells = std::hypot(half_along_m, half_across_m) / grid.resolution_m + 1;
  if (!std::isfinite(gx) || !std::isfinite(gy) || !std::isfinite(r_cells)) return;
  // Clamped as doubles, so that a rectangle far outside the grid cannot overflow an int.
  const auto clamp_to = [](double v, int hi) { return static_cast<int>(std::clamp(v, -1.0, static_cast<double>(hi))); };
  const int x0 = std::max(0, clamp_to(std::floor(gx - r_cells), grid.width));
  const int x1 = std::min(grid.width - 1, clamp_to(std::ceil(gx + r_cells), grid.width));
  const int y0 = std::max(0, clamp_to(std::floor(gy - r_cells), grid.height));
  const int y1 = std::min(grid.height - 1, clamp_to(std::ceil(gy + r_cells), grid.height));
  for (int y = y0; y <= y1; ++y) {
    for (int x = x0; x <= x1; ++x) {
      const Eigen::Vector2d p = grid.cell_centre_m(x, y) - center_m;
      const double u = c * p.x() + s * p.y(), v = -s * p.x() + c * p.y();
      if (std::abs(u) <= half_along_m && std::abs(v) <= half_across_m) visit(grid.index(x, y));
    }
  }
}

// The region's outer boundary through the centres of its boundary cells (holes are not in it).
std::vector<Eigen::Vector2d> region_polygon(const OccupancyGrid& grid, const cv::Mat& labels, int label,
                                            const cv::Rect& bounds) {
  const cv::Mat mask = labels(bounds) == label;
  std::vector<std::vector<cv::Point>> contours;
  cv::findContours(mask, contours, cv::RETR_EXTERNAL, cv::CHAIN_APPROX_SIMPLE, bounds.tl());
  if (contours.empty()) return {};
  const auto largest = std::max_element(contours.begin(), contours.end(), [](const auto& a, const auto& b) {
    return std::abs(cv::contourArea(a)) < std::abs(cv::contourArea(b));
  });
  std::vector<cv::Point> simplified;
  cv::approxPolyDP(*largest, simplified, 0.7, true);
  std::vector<Eigen::Vector2d> polygon;
  for (const cv::Point& p : simplified) polygon.push_back(grid.cell_centre_m(p.x, p.y));
  double twice_area = 0;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Eigen::Vector2d& a = polygon[i];
    const Eigen::Vector2d& b = polygon[(i + 1) % polygon.size()];
    twice_area += a.x() * b.y() - b.x() * a.y();
  }
  if (twice_area < 0) std::reverse(polygon.begin(), polygon.end());
  return polygon;
}

}  // namespace

StorageResult find_storage(const OccupancyGrid& decluttered, const std::optional<FlowInput>& flow,
                           const std::vector<PickSlot>& pick_slots, const StorageOptions& options,
                           const ResourceLimits& limits, const std::vector<RobotPath>& robot_paths) {
  if (auto e = options.Validate()) throw std::invalid_argument("storage options: " + e->field + " " + e->rule);
  if (auto e = decluttered.Validate()) throw std::invalid_argument("storage map: " + e->field + " " + e->rule);
  if (decluttered.cells.size() > limits.max_grid_cells) {
    throw std::invalid_argument("storage map: " + std::to_string(decluttered.width) + " x " +
                                std::to_string(decluttered.height) + " = " + std::to_string(decluttered.cells.size()) +
                                " cells, more than the limit max_grid_cells = " + std::to_string(limits.max_grid_cells));
  }
  if (flow && !(std::isfinite(flow->cell_m) && flow->cell_m > 0)) {
    throw std::invalid_argument("storage flow: cell_m must be finite and > 0");
  }
  StorageResult result;
  result.grid = decluttered;
  result.grid.cells.clear();
  const std::size_t n = decluttered.cells.size();
  const double cell_area_m2 = decluttered.resolution_m * decluttered.resolution_m;
  result.storage.assign(n, 0);
  result.busy.assign(n, 0);

  std::size_t traversable = 0;
  for (std::int8_t c : decluttered.cells) traversable += is_free(c) ? 1 : 0;
  result.traversable_area_m2 = static_cast<double>(traversable) * cell_area_m2;
  if (traversable == 0) {
    result.status = StorageStatus::kNoTraversableCells;
    result.notes.push_back("the map has no free cell: no storage can be suggested");
    return result;
  }

  // Busy: each traversable cell takes the intensity of the flow location whose square covers it.
  if (flow && !flow->locations.empty()) {
    result.used_flow = true;
    std::vector<double> intensity(n, 0.0);
    const double half_m = flow->cell_m / 2;
    for (const FlowIntensity& location : flow->locations) {
      if (!(location.intensity > 0) || !location.position_m.allFinite()) continue;
      // The flow map's cells are axis-aligned squares in the map frame.
      for_cells_in_rectangle(decluttered, location.position_m, 0.0, half_m, half_m, [&](std::size_t i) {
        intensity[i] = std::max(intensity[i], location.intensity);
      });
    }
    std::vector<double> ranked;
    ranked.reserve(traversable);
    for (std::size_t i = 0; i < n; ++i) {
      if (is_free(decluttered.cells[i])) ranked.push_back(intensity[i]);
    }
    const std::size_t busy_cells = static_cast<std::size_t>(std::ceil(options.busy_share * static_cast<double>(ranked.size())));
    if (busy_cells > 0) {
      std::nth_element(ranked.begin(), ranked.begin() + static_cast<std::ptrdiff_t>(busy_cells - 1), ranked.end(),
                       std::greater<>());
      result.busy_intensity_threshold = ranked[busy_cells - 1];
      if (result.busy_intensity_threshold <= 0) {
        // Fewer cells than the share saw anybody: every cell that did is busy.
        double lowest_seen = 0;
        for (double v : ranked) {
          if (v > 0 && (lowest_seen == 0 || v < lowest_seen)) lowest_seen = v;
        }
        result.busy_intensity_threshold = lowest_seen;
      }
    }
    // Cells with no observation are never busy, whatever the share.
    const double threshold = result.busy_intensity_threshold;
    if (busy_cells > 0 && threshold > 0) {
      std::size_t busy = 0;
      for (std::size_t i = 0; i < n; ++i) {
        if (is_free(decluttered.cells[i]) && intensity[i] >= threshold) {
          result.busy[i] = 1;
          ++busy;
        }
      }
      result.busy_area_m2 = static_cast<double>(busy) * cell_area_m2;
      for (const FlowIntensity& location : flow->locations) {
        if (location.intensity >= threshold && location.position_m.allFinite()) {
          result.busy_locations_m.push_back(location.position_m);
        }
      }
    }
  } else if (flow) {
    result.notes.push_back("the flow map has no locations: storage from traversability alone");
  } else {
    result.notes.push_back("no flow data: storage from traversability alone (people's paths are not avoided)");
  }

  std::vector<std::uint8_t> blocked(n, 0);
  for (std::size_t i = 0; i < n; ++i) blocked[i] = (!is_free(decluttered.cells[i]) || result.busy[i]) ? 1 : 0;
  for (const PickSlot& slot : pick_slots) {
    // The slot and the aisle in front of it (the rack side is occupied anyway), grown along the
    // rack as well, so the aisle stays open past the rack's end slots: its mouth is not storage.
    for_cells_in_rectangle(decluttered, slot.center_m.head<2>(), slot.yaw_rad, slot.along_m / 2 + options.slot_access_m,
                           slot.depth_m / 2 + options.slot_access_m, [&](std::size_t i) { blocked[i] = 1; });
  }

  // Aisles and corridors: free floor outside the opening of the free space by a disc of half
  // open_floor_width_m, i.e. where no such disc fits.
  const double half_cell_diagonal_m = M_SQRT1_2 * decluttered.resolution_m;
  if (options.open_floor_width_m > 0) {
    std::vector<std::uint8_t> not_free(n, 0);
    for (std::size_t i = 0; i < n; ++i) not_free[i] = is_free(decluttered.cells[i]) ? 0 : 1;
    const cv::Mat to_structure = distance_to(decluttered, not_free, true);
    std::vector<std::uint8_t> disc_centres(n, 0);
    for (int y = 0; y < decluttered.height; ++y) {
      for (int x = 0; x < decluttered.width; ++x) {
        // Centre-to-centre distances: a cell's free reach is half a cell less.
        disc_centres[decluttered.index(x, y)] = to_structure.at<float>(y, x) - 0.5 * decluttered.resolution_m >= options.open_floor_width_m / 2;
      }
    }
    const cv::Mat to_disc_centre = distance_to(decluttered, disc_centres, false);
    std::size_t corridor = 0;
    for (int y = 0; y < decluttered.height; ++y) {
      for (int x = 0; x < decluttered.width; ++x) {
        const std::size_t i = decluttered.index(x, y);
        if (!is_free(decluttered.cells[i]) || to_disc_centre.at<float>(y, x) <= options.open_floor_width_m / 2) continue;
        blocked[i] = 1;
        ++corridor;
      }
    }
    result.corridor_area_m2 = static_cast<double>(corridor) * cell_area_m2;
  }
  // The robots' own paths, kept clear by path_clearance_m.
  std::optional<cv::Mat> to_path;
  if (!robot_paths.empty()) {
    const std::vector<std::uint8_t> path_cells = detail::rasterised_paths(decluttered, robot_paths);
    to_path = distance_to(decluttered, path_cells, false);
    std::size_t near_path = 0;
    for (int y = 0; y < decluttered.height; ++y) {
      for (int x = 0; x < decluttered.width; ++x) {
        near_path += is_free(decluttered.cells[decluttered.index(x, y)]) && to_path->at<float>(y, x) <= options.path_clearance_m;
      }
    }
    result.path_area_m2 = static_cast<double>(near_path) * cell_area_m2;
  } else {
    result.notes.push_back("no robot paths: the floor the robots drive is not kept clear (give the poses)");
  }

  // Centres: a pallet in any orientation with clearance around it. Cell distances are centre to
  // centre; a blocked cell's nearest corner can be up to half a cell diagonal closer.
  const double reach_m = options.clearance_m + options.pallet_half_diagonal_m();
  const double path_reach_m = options.path_clearance_m + options.pallet_half_diagonal_m();
  const cv::Mat to_blocked = distance_to(decluttered, blocked, true);
  std::vector<std::uint8_t> centres(n, 0);
  bool any_centre = false;
  for (int y = 0; y < decluttered.height; ++y) {
    for (int x = 0; x < decluttered.width; ++x) {
      if (to_path && to_path->at<float>(y, x) - half_cell_diagonal_m < path_reach_m) continue;
      if (to_blocked.at<float>(y, x) - half_cell_diagonal_m >= reach_m) {
        centres[decluttered.index(x, y)] = 1;
        any_centre = true;
      }
    }
  }
  if (!any_centre) {
    result.notes.push_back("no free place fits a pallet with the clearance asked for");
    result.reachable_area_m2 = result.reachable_with_storage_m2 =
        ReachabilityCheck(decluttered, options.robot_radius_m, options.min_cut_off_area_m2).change(std::vector<std::uint8_t>(n, 0)).reachable_before_m2;
    return result;
  }
  const cv::Mat to_centre = distance_to(decluttered, centres, false);
  cv::Mat storage_image(decluttered.height, decluttered.width, CV_8U, cv::Scalar(0));
  for (int y = 0; y < decluttered.height; ++y) {
    for (int x = 0; x < decluttered.width; ++x) {
      if (to_centre.at<float>(y, x) <= options.pallet_half_diagonal_m()) storage_image.at<std::uint8_t>(y, x) = 255;
    }
  }

  // Never blocks: the storage floor is cut into tiles of reachability_tile_m (per connected piece),
  // taken from the largest piece down; a tile whose pallets would split the floor a robot can reach
  // is left free (the tiles taken before it stand too).
  const ReachabilityCheck reachability(decluttered, options.robot_radius_m, options.min_cut_off_area_m2);
  {
    cv::Mat piece_labels, piece_stats, piece_centroids;
    cv::connectedComponentsWithStats(storage_image, piece_labels, piece_stats, piece_centroids, 8, CV_32S);
    const double tile_cells_d = std::clamp(options.reachability_tile_m / decluttered.resolution_m, 1.0,
                                           static_cast<double>(std::max(decluttered.width, decluttered.height)));
    const int tile_cells = static_cast<int>(std::lround(tile_cells_d));
    std::map<std::tuple<int, int, int>, std::vector<std::size_t>> units;  // (piece, tile y, tile x) -> cells
    for (int y = 0; y < decluttered.height; ++y) {
      for (int x = 0; x < decluttered.width; ++x) {
        const int piece = piece_labels.at<int>(y, x);
        if (piece > 0) units[{piece, y / tile_cells, x / tile_cells}].push_back(decluttered.index(x, y));
      }
    }
    std::vector<const std::pair<const std::tuple<int, int, int>, std::vector<std::size_t>>*> order;
    for (const auto& unit : units) order.push_back(&unit);
    std::stable_sort(order.begin(), order.end(), [&](const auto* a, const auto* b) {
      return piece_stats.at<int>(std::get<0>(a->first), cv::CC_STAT_AREA) > piece_stats.at<int>(std::get<0>(b->first), cv::CC_STAT_AREA);
    });
    std::vector<std::uint8_t> taken(n, 0);
    double dropped_m2 = 0;
    for (const auto* unit : order) {
      for (std::size_t i : unit->second) taken[i] = 1;
      if (!reachability.change(taken).blocks()) continue;
      for (std::size_t i : unit->second) taken[i] = 0;
      ++result.tiles_dropped_for_reachability;
      dropped_m2 += static_cast<double>(unit->second.size()) * cell_area_m2;
    }
    // What is left must still hold whole pallets: keep the centres whose footprint lies in taken
    // tiles only, and their footprints (a tile left free can leave a strip of a neighbour's
    // footprint behind, too narrow for a pallet).
    std::vector<std::uint8_t> untaken(n, 0);
    for (std::size_t i = 0; i < n; ++i) untaken[i] = taken[i] ? 0 : 1;
    const cv::Mat to_untaken = distance_to(decluttered, untaken, false);
    std::vector<std::uint8_t> whole(n, 0);
    bool any_whole = false;
    for (int y = 0; y < decluttered.height; ++y) {
      for (int x = 0; x < decluttered.width; ++x) {
        const std::size_t i = decluttered.index(x, y);
        whole[i] = centres[i] && to_untaken.at<float>(y, x) > options.pallet_half_diagonal_m();
        any_whole = any_whole || whole[i];
      }
    }
    const cv::Mat to_whole = distance_to(decluttered, whole, false);
    for (int y = 0; y < decluttered.height; ++y) {
      for (int x = 0; x < decluttered.width; ++x) {
        const bool keep = any_whole && to_whole.at<float>(y, x) <= options.pallet_half_diagonal_m();
        storage_image.at<std::uint8_t>(y, x) = keep ? 255 : 0;
      }
    }
    if (result.tiles_dropped_for_reachability > 0) {
      char note[160];
      std::snprintf(note, sizeof note, "%zu tiles (%.1f m2) left free: storing there would cut floor off from the rest",
                    result.tiles_dropped_for_reachability, dropped_m2);
      result.notes.push_back(note);
    }
  }

  cv::Mat labels, stats, centroids;
  const int count = cv::connectedComponentsWithStats(storage_image, labels, stats, centroids, 8, CV_32S);
  std::vector<StorageRegion> regions;
  std::vector<std::uint8_t> kept(static_cast<std::size_t>(count), 0);
  for (int label = 1; label < count; ++label) {
    const int cells = stats.at<int>(label, cv::CC_STAT_AREA);
    const double area_m2 = cells * cell_area_m2;
    if (area_m2 < options.min_region_area_m2) continue;
    StorageRegion region;
    region.cells = cells;
    region.area_m2 = area_m2;
    region.centroid_m = decluttered.cell_centre_m(0, 0) +
                        (decluttered.cell_centre_m(1, 0) - decluttered.cell_centre_m(0, 0)) * (centroids.at<double>(label, 0)) +
                        (decluttered.cell_centre_m(0, 1) - decluttered.cell_centre_m(0, 0)) * (centroids.at<double>(label, 1));
    const cv::Rect bounds(stats.at<int>(label, cv::CC_STAT_LEFT), stats.at<int>(label, cv::CC_STAT_TOP),
                          stats.at<int>(label, cv::CC_STAT_WIDTH), stats.at<int>(label, cv::CC_STAT_HEIGHT));
    region.polygon_m = region_polygon(decluttered, labels, label, bounds);
    region.id = label;  // renumbered below
    regions.push_back(std::move(region));
    kept[static_cast<std::size_t>(label)] = 1;
  }
  std::stable_sort(regions.begin(), regions.end(), [](const StorageRegion& a, const StorageRegion& b) { return a.cells > b.cells; });
  for (int y = 0; y < decluttered.height; ++y) {
    for (int x = 0; x < decluttered.width; ++x) {
      result.storage[decluttered.index(x, y)] = kept[static_cast<std::size_t>(labels.at<int>(y, x))];
    }
  }
  const ReachabilityChange final_change = reachability.change(result.storage);
  result.reachable_area_m2 = final_change.reachable_before_m2;
  result.reachable_with_storage_m2 = final_change.reachable_after_m2;
  for (std::size_t i = 0; i < regions.size(); ++i) regions[i].id = static_cast<int>(i) + 1;
  result.regions = std::move(regions);
  std::size_t storage_cells = 0;
  for (std::uint8_t s : result.storage) storage_cells += s;
  result.storage_area_m2 = static_cast<double>(storage_cells) * cell_area_m2;
  return result;
}

}  // namespace semmap::storage
