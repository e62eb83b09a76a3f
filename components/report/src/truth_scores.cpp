#include "semmap/report/truth_scores.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <set>

#include "semmap/places/rand_index.hpp"
#include "semmap/sim/outputs.hpp"
#include "semmap/sim/places.hpp"
#include "semmap/storage/robot_paths.hpp"

namespace semmap::report {
namespace {

// The height band of the truth maps: the occupancy component's defaults (docs/methods/occupancy.md).
constexpr double kBandMin_m = 0.1;
constexpr double kBandMax_m = 2.0;

PickSlot slot_in_world(PickSlot slot, const Eigen::Isometry2d& T_world_map) {
  const Eigen::Vector2d xy = T_world_map * slot.center_m.head<2>();
  slot.center_m.x() = xy.x();
  slot.center_m.y() = xy.y();
  slot.yaw_rad += std::atan2(T_world_map.linear()(1, 0), T_world_map.linear()(0, 0));  // the map's yaw in the world
  return slot;
}

// Whether a cell within radius_m of p_world is known (free or occupied) in the grid.
bool near_known_cell(const OccupancyGrid& grid, const Eigen::Vector2d& p_world, double radius_m) {
  const double c = std::cos(grid.origin_yaw_rad), s = std::sin(grid.origin_yaw_rad);
  const double dx = p_world.x() - grid.origin_x_m, dy = p_world.y() - grid.origin_y_m;
  const double u = (c * dx + s * dy) / grid.resolution_m, v = (-s * dx + c * dy) / grid.resolution_m;
  const int reach = static_cast<int>(std::ceil(radius_m / grid.resolution_m));
  const int cx = static_cast<int>(std::floor(u)), cy = static_cast<int>(std::floor(v));
  if (cx < -reach || cy < -reach || cx >= grid.width + reach || cy >= grid.height + reach) return false;
  for (int y = cy - reach; y <= cy + reach; ++y) {
    for (int x = cx - reach; x <= cx + reach; ++x) {
      if (!grid.contains(x, y) || grid.at(x, y) == OccupancyGrid::kUnknown) continue;
      const double ex = (x + 0.5 - u) * grid.resolution_m, ey = (y + 0.5 - v) * grid.resolution_m;
      if (ex * ex + ey * ey <= radius_m * radius_m) return true;
    }
  }
  return false;
}

double yaw_of(const Eigen::Isometry2d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

// The world-frame position of the keyframe nearest `stamp_ns` within the tolerance; nullopt when
// none is near enough or two keyframes at the nearest stamp lie apart (two robots at one stamp).
std::optional<Eigen::Vector2d> keyframe_position(const Trajectory& poses, std::int64_t stamp_ns,
                                                 const Eigen::Isometry2d& T_world_map) {
  const auto tolerance_ns = static_cast<std::int64_t>(kPlaceStampTolerance_s * 1e9);
  std::int64_t best_ns = std::numeric_limits<std::int64_t>::max();
  std::optional<Eigen::Vector2d> best;
  bool ambiguous = false;
  for (const PoseStamped& pose : poses) {
    const std::int64_t dt = std::abs(pose.stamp_ns - stamp_ns);
    if (dt > tolerance_ns || dt > best_ns) continue;
    const Eigen::Vector2d p = pose.T_frame_body.translation().head<2>();
    if (dt == best_ns && best) {
      ambiguous = ambiguous || (p - *best).norm() > 0.5;
      continue;
    }
    best_ns = dt;
    best = p;
    ambiguous = false;
  }
  if (!best || ambiguous) return std::nullopt;
  return T_world_map * *best;
}

PlacesAgreement score_places(const PlaceSummary& places, const Trajectory& poses, const sim::BuiltWorld& world,
                             const Eigen::Isometry2d& T_world_map) {
  PlacesAgreement out;
  std::vector<int> categories;
  std::vector<std::string> aisle, region;
  for (const PlaceScanCategory& scan : places.scan_categories) {
    const std::optional<Eigen::Vector2d> p = keyframe_position(poses, scan.stamp_ns, T_world_map);
    if (!p) {
      ++out.unplaced;
      continue;
    }
    const sim::PlaceLabel label = sim::place_label(world, *p);
    categories.push_back(scan.category);
    aisle.push_back(label.aisle);
    region.push_back(label.region);
  }
  out.scored = categories.size();
  const auto distinct = [](const auto& v) { return static_cast<int>(std::set(v.begin(), v.end()).size()); };
  out.categories = distinct(categories);
  out.aisle_labels = distinct(aisle);
  out.region_labels = distinct(region);
  if (out.scored > 0) {
    out.ari_aisle = places::adjusted_rand_index(categories, places::label_ids(aisle));
    out.ari_region = places::adjusted_rand_index(categories, places::label_ids(region));
  }
  return out;
}

// Distance from p to segment ab, and the segment's direction (unit; +x when a == b).
std::pair<double, Eigen::Vector2d> to_segment(const Eigen::Vector2d& p, const Eigen::Vector2d& a, const Eigen::Vector2d& b) {
  const Eigen::Vector2d ab = b - a;
  const double length2 = ab.squaredNorm();
  if (length2 <= 0.0) return {(p - a).norm(), Eigen::Vector2d::UnitX()};
  const double t = std::clamp((p - a).dot(ab) / length2, 0.0, 1.0);
  return {(p - (a + t * ab)).norm(), ab / std::sqrt(length2)};
}

FlowAgreement score_flow(const flow::CliffMap& cliff, const std::vector<sim::PeopleFlow>& flows,
                         const Eigen::Isometry2d& T_world_map) {
  FlowAgreement out;
  const double yaw = yaw_of(T_world_map);
  const double tolerance_rad = kFlowAngleTolerance_deg * std::numbers::pi / 180.0;
  for (const flow::CliffLocation& location : cliff.locations) {
    const flow::CliffComponent* strongest = location.strongest();
    if (strongest == nullptr) continue;
    const Eigen::Vector2d p = T_world_map * location.position_m;
    double nearest_m = std::numeric_limits<double>::infinity();
    Eigen::Vector2d direction = Eigen::Vector2d::UnitX();
    for (const sim::PeopleFlow& f : flows) {
      for (std::size_t i = 0; i + 1 < f.path_m.size(); ++i) {
        const auto [d, u] = to_segment(p, f.path_m[i], f.path_m[i + 1]);
        if (d < nearest_m) {
          nearest_m = d;
          direction = u;
        }
      }
    }
    if (nearest_m > kFlowPathDistance_m) continue;
    ++out.on_flows;
    const double heading = strongest->heading_rad + yaw;
    // Either way along the path: the angle between the lines, modulo 180 degrees.
    const double off = std::abs(std::remainder(heading - std::atan2(direction.y(), direction.x()), std::numbers::pi));
    if (off <= tolerance_rad) ++out.along;
  }
  return out;
}

}  // namespace

OccupancyGrid grid_in_world(const OccupancyGrid& grid, const Eigen::Isometry2d& T_world_map) {
  OccupancyGrid moved = grid;
  const Eigen::Vector2d origin = T_world_map * Eigen::Vector2d(grid.origin_x_m, grid.origin_y_m);
  moved.origin_x_m = origin.x();
  moved.origin_y_m = origin.y();
  moved.origin_yaw_rad = grid.origin_yaw_rad + std::atan2(T_world_map.linear()(1, 0), T_world_map.linear()(0, 0));
  return moved;
}

TruthScores score_against_world(const SemanticMap& map, const sim::BuiltWorld& world,
                                const Eigen::Isometry2d& T_world_map) {
  TruthScores scores;
  if (map.pick_slots) {
    std::vector<PickSlot> detected;
    for (const PickSlot& slot : *map.pick_slots) detected.push_back(slot_in_world(slot, T_world_map));
    scores.pick_slots = shelves::evaluate_slots(detected, world.pick_slots);
    if (map.occupancy) {
      const OccupancyGrid occupancy_world = grid_in_world(*map.occupancy, T_world_map);
      std::vector<PickSlot> seen;
      for (const PickSlot& slot : world.pick_slots) {
        if (near_known_cell(occupancy_world, slot.center_m.head<2>(), kSeenSlotRadius_m)) seen.push_back(slot);
      }
      scores.seen_truth_slots = seen.size();
      scores.pick_slots_seen = shelves::evaluate_slots(detected, seen);
    }
  }
  if (map.flow && !world.world.people.flows.empty()) scores.flow = score_flow(*map.flow, world.world.people.flows, T_world_map);
  if (map.places && !map.places->scan_categories.empty()) {
    PlacesAgreement places = score_places(*map.places, map.keyframe_poses, world, T_world_map);
    if (places.scored > 0) scores.places = places;
  }
  const double resolution_m = map.occupancy ? map.occupancy->resolution_m : 0.05;
  const auto truth = [&](sim::TrueLayer layer) {
    return sim::true_occupancy(world, resolution_m, kBandMin_m, kBandMax_m, layer);
  };
  const bool declutter_inputs_match = map.occupancy && map.decluttered &&
                                      map.occupancy_version == map.decluttered_input_version;
  if (!declutter_inputs_match && !map.storage) return scores;
  const OccupancyGrid structure = truth(sim::TrueLayer::kStructure);
  const OccupancyGrid rack_goods = truth(sim::TrueLayer::kRackGoods);
  const OccupancyGrid clutter = truth(sim::TrueLayer::kClutter);
  if (declutter_inputs_match) {
    scores.declutter = declutter::evaluate_declutter(grid_in_world(*map.occupancy, T_world_map),
                                                     grid_in_world(*map.decluttered, T_world_map), structure,
                                                     rack_goods, clutter);
  }
  if (map.storage) {
    OccupancyGrid mask = map.storage->grid;
    mask.cells.assign(map.storage->storage.size(), OccupancyGrid::kFree);
    for (std::size_t i = 0; i < mask.cells.size(); ++i) {
      if (map.storage->storage[i] != 0) mask.cells[i] = OccupancyGrid::kOccupied;
    }
    const OccupancyGrid mask_world = grid_in_world(mask, T_world_map);
    const OccupancyGrid truth_map = truth(sim::TrueLayer::kAll);
    scores.storage = storage::evaluate_storage(mask_world, truth_map, structure, rack_goods, clutter, {});
    if (!map.keyframe_poses.empty()) {
      std::vector<Eigen::Vector2d> positions;
      for (const PoseStamped& pose : map.keyframe_poses) positions.push_back(T_world_map * pose.T_frame_body.translation().head<2>());
      scores.storage_blocking = storage::evaluate_storage_blocking(mask_world, truth_map, storage::robot_paths(positions),
                                                                   kStorageNearPath_m, kStorageRobotRadius_m);
    }
  }
  return scores;
}

}  // namespace semmap::report
