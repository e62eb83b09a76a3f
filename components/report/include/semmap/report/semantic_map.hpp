#pragma once
// One robot's (or the fleet's) semantic map as a reader of the map topics sees it: the latest of
// each layer, each optional (a layer nobody published is absent, not empty). What the report
// component collects and summarises at the end of a run.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/flow/cliff_map.hpp"
#include "semmap/storage/storage_finder.hpp"

namespace semmap::report {

struct PlaceScanCategory {
  std::int64_t stamp_ns = 0;  // the scan's stamp (a keyframe's, when the fleet republished it)
  int category = 0;
};

struct PlaceSummary {
  std::size_t scans = 0;
  double delta = 0.0;
  std::vector<std::uint32_t> category_sizes;  // scans per category, category order
  std::vector<PlaceScanCategory> scan_categories;  // per scan, in the message's order
};

struct SemanticMap {
  std::string robot_id;
  Trajectory keyframe_poses;                 // semmap/poses, map frame
  std::optional<OccupancyGrid> occupancy;    // semmap/occupancy
  std::uint64_t occupancy_version = 0;
  std::optional<OccupancyGrid> decluttered;  // semmap/decluttered (ROSE's output map)
  std::uint64_t decluttered_input_version = 0;  // the occupancy version it was made from
  std::optional<std::vector<PickSlot>> pick_slots;
  std::optional<flow::CliffMap> flow;
  std::optional<storage::StorageResult> storage;
  std::optional<PlaceSummary> places;
};

}  // namespace semmap::report
