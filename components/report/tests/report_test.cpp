// The report on a semantic map made of the simulator's own truth: every score must then be
// perfect, a map frame moved away from the world's must be put back by T_world_map, and every
// image must be written.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "semmap/report/report_outputs.hpp"
#include "semmap/places/rand_index.hpp"
#include "semmap/report/truth_scores.hpp"
#include "semmap/sim/outputs.hpp"
#include "semmap/sim/places.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::report {
namespace {

const sim::BuiltWorld& orkla() {
  static const sim::BuiltWorld world = sim::build_world(
      sim::read_world(config::Node::load_file(std::string(SEMMAP_SOURCE_DIR) + "/config/worlds/orkla_like.yaml")));
  return world;
}

// The truth as if semmap had found it exactly: the true 2D map, clutter removed, the true slots,
// storage on one free 2 m square in the open floor.
SemanticMap perfect_map(const sim::BuiltWorld& world) {
  SemanticMap map;
  map.robot_id = "fleet";
  map.occupancy = sim::true_occupancy(world, 0.1, 0.1, 2.0);
  map.occupancy_version = 3;
  OccupancyGrid decluttered = *map.occupancy;
  const OccupancyGrid clutter = sim::true_occupancy(world, 0.1, 0.1, 2.0, sim::TrueLayer::kClutter);
  for (std::size_t i = 0; i < decluttered.cells.size(); ++i) {
    if (clutter.cells[i] >= 65) decluttered.cells[i] = OccupancyGrid::kFree;
  }
  map.decluttered = decluttered;
  map.decluttered_input_version = 3;
  map.pick_slots = world.pick_slots;
  storage::StorageResult storage;
  storage.grid = decluttered;
  storage.storage.assign(decluttered.cells.size(), 0);
  storage.busy.assign(decluttered.cells.size(), 0);
  int storage_cells = 0;
  for (int y = 0; y < decluttered.height && storage_cells < 400; ++y) {
    for (int x = 0; x < decluttered.width && storage_cells < 400; ++x) {
      // Free cells with free neighbours 1 m around: open floor.
      bool open = true;
      for (int dy = -10; dy <= 10 && open; ++dy) {
        for (int dx = -10; dx <= 10 && open; ++dx) {
          open = decluttered.contains(x + dx, y + dy) && (*map.occupancy).at(x + dx, y + dy) == OccupancyGrid::kFree;
        }
      }
      if (open) {
        storage.storage[decluttered.index(x, y)] = 1;
        ++storage_cells;
      }
    }
  }
  storage.storage_area_m2 = storage_cells * 0.01;
  map.storage = storage;
  map.places = PlaceSummary{12, 0.1, {7, 5}, {}};
  return map;
}

TEST(TruthScores, TheTruthItselfScoresPerfectly) {
  const SemanticMap map = perfect_map(orkla());
  const TruthScores scores = score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  ASSERT_TRUE(scores.pick_slots);
  EXPECT_EQ(scores.pick_slots->false_positives, 0u);
  EXPECT_EQ(scores.pick_slots->false_negatives, 0u);
  EXPECT_DOUBLE_EQ(scores.pick_slots->f1, 1.0);
  ASSERT_TRUE(scores.declutter);
  EXPECT_GT(scores.declutter->clutter_cells, 100u);
  EXPECT_DOUBLE_EQ(scores.declutter->clutter_removed_share(), 1.0);
  EXPECT_DOUBLE_EQ(scores.declutter->structure_kept_share(), 1.0);
  ASSERT_TRUE(scores.storage);
  EXPECT_EQ(scores.storage->storage_cells, 400u);
  EXPECT_EQ(scores.storage->on_structure, 0u);
  EXPECT_DOUBLE_EQ(scores.storage->free_and_quiet_share(), 1.0);
}

TEST(TruthScores, AMapFrameMovedAwayFromTheWorldsIsPutBackByTWorldMap) {
  // Every layer expressed in a frame 7 m east, 3 m north and turned 90° from the world's.
  const Eigen::Isometry2d T_world_map = Eigen::Translation2d(7.0, 3.0) * Eigen::Rotation2Dd(M_PI / 2);
  const Eigen::Isometry2d T_map_world = T_world_map.inverse();
  SemanticMap map = perfect_map(orkla());
  for (PickSlot& slot : *map.pick_slots) {
    const Eigen::Vector2d xy = T_map_world * slot.center_m.head<2>();
    slot.center_m.head<2>() = xy;
    slot.yaw_rad -= M_PI / 2;
  }
  const auto move = [&](OccupancyGrid& grid) { grid = grid_in_world(grid, T_map_world); };
  move(*map.occupancy);
  move(*map.decluttered);
  move(map.storage->grid);

  const TruthScores unaligned = score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  EXPECT_LT(unaligned.pick_slots->f1, 0.2);
  const TruthScores aligned = score_against_world(map, orkla(), T_world_map);
  EXPECT_DOUBLE_EQ(aligned.pick_slots->f1, 1.0);
  EXPECT_DOUBLE_EQ(aligned.declutter->structure_kept_share(), 1.0);
  EXPECT_DOUBLE_EQ(aligned.declutter->clutter_removed_share(), 1.0);
  EXPECT_EQ(aligned.storage->on_structure, 0u);
}

TEST(TruthScores, GridInWorldMovesEveryCellCentreByTheTransform) {
  OccupancyGrid grid;
  grid.width = 7;
  grid.height = 4;
  grid.resolution_m = 0.25;
  grid.origin_x_m = -1.0;
  grid.origin_y_m = 2.0;
  grid.origin_yaw_rad = 0.3;
  grid.cells.assign(28, OccupancyGrid::kFree);
  const Eigen::Isometry2d T = Eigen::Translation2d(5.0, -3.0) * Eigen::Rotation2Dd(1.1);
  const OccupancyGrid moved = grid_in_world(grid, T);
  for (const auto& [x, y] : {std::pair{0, 0}, {6, 0}, {0, 3}, {6, 3}, {3, 2}}) {
    EXPECT_LT((moved.cell_centre_m(x, y) - T * grid.cell_centre_m(x, y)).norm(), 1e-12) << x << ", " << y;
  }
}

TEST(TruthScores, SlotsTheMapHasNotSeenAreLeftOutOfTheSeenScore) {
  SemanticMap map = perfect_map(orkla());
  // Only the warehouse west of its middle slot mapped; detections there only.
  OccupancyGrid& occupancy = *map.occupancy;
  std::vector<double> slot_x;
  for (const PickSlot& slot : orkla().pick_slots) slot_x.push_back(slot.center_m.x());
  std::nth_element(slot_x.begin(), slot_x.begin() + slot_x.size() / 2, slot_x.end());
  const double half_m = slot_x[slot_x.size() / 2];
  for (int y = 0; y < occupancy.height; ++y) {
    for (int x = 0; x < occupancy.width; ++x) {
      if (occupancy.cell_centre_m(x, y).x() > half_m) occupancy.at(x, y) = OccupancyGrid::kUnknown;
    }
  }
  std::vector<PickSlot> west;
  std::size_t within_reach = 0;  // slots a known cell can be within the radius of
  for (const PickSlot& slot : orkla().pick_slots) {
    if (slot.center_m.x() < half_m) west.push_back(slot);
    within_reach += slot.center_m.x() < half_m + kSeenSlotRadius_m + occupancy.resolution_m;
  }
  map.pick_slots = west;
  const TruthScores scores = score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  ASSERT_TRUE(scores.pick_slots_seen);
  EXPECT_GE(scores.seen_truth_slots, west.size());
  EXPECT_LE(scores.seen_truth_slots, within_reach);
  EXPECT_LT(within_reach, orkla().pick_slots.size());
  EXPECT_DOUBLE_EQ(scores.pick_slots->precision, 1.0);
  EXPECT_DOUBLE_EQ(scores.pick_slots_seen->precision, 1.0);
  EXPECT_DOUBLE_EQ(scores.pick_slots_seen->recall, static_cast<double>(west.size()) / scores.seen_truth_slots);
  EXPECT_GT(scores.pick_slots_seen->recall, scores.pick_slots->recall);
}

// Positions every 0.5 m along the world's people flows, with each step's direction.
std::vector<std::pair<Eigen::Vector2d, double>> along_the_flows(const sim::BuiltWorld& world) {
  std::vector<std::pair<Eigen::Vector2d, double>> out;
  for (const sim::PeopleFlow& f : world.world.people.flows) {
    for (std::size_t i = 0; i + 1 < f.path_m.size(); ++i) {
      const Eigen::Vector2d step = f.path_m[i + 1] - f.path_m[i];
      for (double t = 0.25; t < step.norm(); t += 0.5) {
        out.push_back({f.path_m[i] + step.normalized() * t, std::atan2(step.y(), step.x())});
      }
    }
  }
  return out;
}

TEST(TruthScores, FlowIsScoredByHowItsStrongestDirectionFollowsThePeopleFlows) {
  SemanticMap map = perfect_map(orkla());
  const auto points = along_the_flows(orkla());
  ASSERT_GT(points.size(), 50u);
  const auto cliff_heading = [&](double turn_rad) {
    flow::CliffMap cliff;
    for (const auto& [p, heading] : points) {
      flow::CliffLocation l;
      l.position_m = p;
      l.components.push_back({1.0, std::fmod(heading + turn_rad + 4 * M_PI, 2 * M_PI), 1.2, Eigen::Matrix2d::Identity()});
      cliff.locations.push_back(l);
    }
    flow::CliffLocation far;  // nowhere near a flow: not scored
    far.position_m = {-50.0, -50.0};
    far.components.push_back({1.0, 0.0, 1.0, Eigen::Matrix2d::Identity()});
    cliff.locations.push_back(far);
    return cliff;
  };
  map.flow = cliff_heading(0.0);
  TruthScores scores = score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  ASSERT_TRUE(scores.flow);
  EXPECT_EQ(scores.flow->on_flows, points.size());
  EXPECT_DOUBLE_EQ(scores.flow->share(), 1.0);
  map.flow = cliff_heading(M_PI);  // walking back along the flow counts
  EXPECT_DOUBLE_EQ(score_against_world(map, orkla(), Eigen::Isometry2d::Identity()).flow->share(), 1.0);
  map.flow = cliff_heading(M_PI / 2);  // across the flows: none follows them
  scores = score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  EXPECT_EQ(scores.flow->along, 0u);
  // The same flow map in a frame turned 90 degrees and moved: headings turn with it.
  const Eigen::Isometry2d T_world_map = Eigen::Translation2d(4.0, -2.0) * Eigen::Rotation2Dd(M_PI / 2);
  flow::CliffMap turned = cliff_heading(0.0);
  for (flow::CliffLocation& l : turned.locations) {
    l.position_m = T_world_map.inverse() * l.position_m;
    l.components[0].heading_rad = std::fmod(l.components[0].heading_rad - M_PI / 2 + 4 * M_PI, 2 * M_PI);
  }
  map.flow = turned;
  scores = score_against_world(map, orkla(), T_world_map);
  EXPECT_EQ(scores.flow->on_flows, points.size());
  EXPECT_DOUBLE_EQ(scores.flow->share(), 1.0);
}

TEST(TruthScores, PlacesAreScoredAgainstTheLabelsAtTheirKeyframesPositions) {
  SemanticMap map = perfect_map(orkla());
  // One keyframe every metre from (10, 5) to (20.5, 40) (through aisles and the cross aisle);
  // each scan categorised exactly by its true aisle label.
  const Eigen::Isometry2d T_world_map = Eigen::Translation2d(2.0, -1.0) * Eigen::Rotation2Dd(0.4);
  map.places = PlaceSummary{};
  std::vector<std::string> labels;
  for (int i = 0; i < 36; ++i) {
    const Eigen::Vector2d p_world(10.0 + 0.3 * i, 5.0 + i);
    PoseStamped pose;
    pose.stamp_ns = 1'000'000'000LL * i;
    pose.T_frame_body.translation().head<2>() = T_world_map.inverse() * p_world;
    map.keyframe_poses.push_back(pose);
    labels.push_back(sim::place_label(orkla(), p_world).aisle);
  }
  const std::vector<int> ids = places::label_ids(labels);
  for (int i = 0; i < 36; ++i) map.places->scan_categories.push_back({1'000'000'000LL * i + 100'000'000, ids[i]});
  map.places->scan_categories.push_back({900'000'000'000LL, 0});  // no keyframe within 0.5 s
  // Two robots' keyframes at one stamp, 20 m apart: that scan cannot be placed.
  PoseStamped other = map.keyframe_poses.back();
  other.T_frame_body.translation().x() += 20.0;
  map.keyframe_poses.push_back(other);
  map.places->scan_categories.push_back({map.keyframe_poses.back().stamp_ns, 1});
  const TruthScores scores = score_against_world(map, orkla(), T_world_map);
  ASSERT_TRUE(scores.places);
  EXPECT_EQ(scores.places->scored, 35u);  // the last keyframe's own scan is ambiguous as well
  EXPECT_EQ(scores.places->unplaced, 3u);
  EXPECT_GE(scores.places->aisle_labels, 2);
  EXPECT_DOUBLE_EQ(scores.places->ari_aisle, 1.0);
}

TEST(TruthScores, StorageIsScoredAgainstTheRobotsPathsOnePerRobot) {
  SemanticMap map = perfect_map(orkla());
  // The storage strip's centre, and two robots whose keyframes interleave in stamp order: one
  // drives through the storage, the other 15 m away.
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  int n = 0;
  for (std::size_t i = 0; i < map.storage->storage.size(); ++i) {
    if (!map.storage->storage[i]) continue;
    centre += map.storage->grid.cell_centre_m(static_cast<int>(i % map.storage->grid.width), static_cast<int>(i / map.storage->grid.width));
    ++n;
  }
  centre /= n;
  const auto drive = [&](double offset_m) {
    map.keyframe_poses.clear();
    for (int i = -10; i <= 10; ++i) {
      for (double y_off : {offset_m, offset_m + 15.0}) {
        PoseStamped pose;
        pose.stamp_ns = 1'000'000'000LL * (i + 10);
        pose.T_frame_body.translation().head<2>() = centre + Eigen::Vector2d(i, y_off);
        map.keyframe_poses.push_back(pose);
      }
    }
    return score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  };
  TruthScores scores = drive(0.0);
  ASSERT_TRUE(scores.storage_blocking);
  EXPECT_GT(scores.storage_blocking->near_path_m2, 1.0);
  // 8 m to one side and 7 m to the other: joined in stamp order, the path would zigzag across
  // the storage at every keyframe; one path per robot passes it by.
  scores = drive(-8.0);
  EXPECT_DOUBLE_EQ(scores.storage_blocking->near_path_m2, 0.0);
}

TEST(TruthScores, ADeclutteredMapOfAnotherOccupancyVersionIsNotScored) {
  SemanticMap map = perfect_map(orkla());
  map.decluttered_input_version = 2;  // made from an older occupancy map than the one kept
  const TruthScores scores = score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  EXPECT_FALSE(scores.declutter);
  EXPECT_TRUE(scores.pick_slots);
  EXPECT_TRUE(scores.storage);
}

TEST(ReportOutputs, WritesAnImagePerLayerAndASummaryNamingEveryLayer) {
  const std::string dir = (std::filesystem::temp_directory_path() / "semmap_report_test").string();
  std::filesystem::remove_all(dir);
  SemanticMap map = perfect_map(orkla());
  map.flow = flow::CliffMap{};  // an empty flow map: drawn over the floor, said to be empty
  const std::vector<std::string> images = write_layer_images(dir, map);
  ASSERT_EQ(images.size(), 5u);
  for (const std::string name : {"occupancy", "decluttered", "pick_slots", "flow", "storage"}) {
    EXPECT_GT(std::filesystem::file_size(dir + "/" + name + ".png"), 1000u) << name;
  }
  const TruthScores scores = score_against_world(map, orkla(), Eigen::Isometry2d::Identity());
  const std::vector<std::string> lines = summary_lines(map, scores);
  ASSERT_EQ(lines.size(), 7u);
  std::ostringstream all;
  for (const std::string& line : lines) all << line << "\n";
  EXPECT_NE(all.str().find(std::to_string(orkla().pick_slots.size()) + " slots"), std::string::npos) << all.str();
  EXPECT_NE(all.str().find("F1 1 "), std::string::npos) << all.str();
  EXPECT_NE(all.str().find("12 scans in 2 categories (7, 5)"), std::string::npos) << all.str();
  EXPECT_NE(all.str().find("0 locations"), std::string::npos) << all.str();

  const auto json = nlohmann::json::parse(summary_json(map, scores, images));
  EXPECT_EQ(json["robot_id"], "fleet");
  EXPECT_EQ(json["layers"]["pick_slots"]["slots"], orkla().pick_slots.size());
  EXPECT_DOUBLE_EQ(json["scores"]["pick_slots"]["f1"].get<double>(), 1.0);
  EXPECT_EQ(json["images"].size(), 5u);
  std::filesystem::remove_all(dir);
}

TEST(ReportOutputs, ALayerNobodyPublishedIsSaidToBeMissingAndHasNoImage) {
  SemanticMap map;
  map.robot_id = "robot1";
  const std::string dir = (std::filesystem::temp_directory_path() / "semmap_report_empty").string();
  std::filesystem::remove_all(dir);
  EXPECT_TRUE(write_layer_images(dir, map).empty());
  const std::vector<std::string> lines = summary_lines(map, std::nullopt);
  int missing = 0;
  for (const std::string& line : lines) missing += line.find("nothing published") != std::string::npos;
  EXPECT_EQ(missing, 6);  // every layer but the (empty) poses
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace semmap::report
