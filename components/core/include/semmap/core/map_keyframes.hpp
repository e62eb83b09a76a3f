#pragma once
// The keyframes of a map on disk, as `semmap map` and the pose_graph component write them and
// `semmap occupancy` reads them (docs/formats.md, "semmap map output"):
//   DIR/keyframes.tum          T_map_sensor of keyframe i on line i (optimised)
//   DIR/keyframes/000000.pcd   keyframe i's cloud in its sensor frame, binary PCD, one per line
// A keyframe's cloud is what the odometry registered: range-cropped and voxel-filtered.

#include <string>
#include <vector>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"

namespace semmap {

struct MapKeyframes {
  Trajectory poses_map;             // T_map_sensor, one per keyframe
  std::vector<PointCloud> clouds;   // sensor frame, same order
};

// The file name of keyframe i's cloud under DIR/keyframes/.
std::string keyframe_cloud_name(std::size_t i);

// Writes DIR/keyframes.tum and DIR/keyframes/NNNNNN.pcd (removing clouds of an older, longer
// run). Throws std::invalid_argument when the counts differ, std::runtime_error naming the file
// that cannot be written.
void write_map_keyframes(const std::string& dir, const MapKeyframes& keyframes);

// Throws ParseError naming the file: keyframes.tum missing or malformed, a cloud missing or
// malformed; a cloud count that differs from the pose count is named with both counts.
MapKeyframes read_map_keyframes(const std::string& dir);

}  // namespace semmap
