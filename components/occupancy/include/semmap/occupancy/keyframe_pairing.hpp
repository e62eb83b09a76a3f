#pragma once
// Keyframe clouds that wait for their pose: the occupancy component gets clouds on
// semmap/keyframes and their map-frame poses, later and repeatedly, on the pose graph's
// trajectory. Both are keyed by stamp only (the trajectory carries no keyframe ids), and real logs
// repeat stamps (csail: 406 scans, 2 stamps; orebro: all 0): keyframes that share a stamp are paired
// with that stamp's poses in order, the k-th keyframe of a stamp with its k-th pose. Both streams
// come from one writer each, reliable and in keyframe order, so the order is the same on both.

#include <cstdint>
#include <map>

#include "semmap/core/point_cloud.hpp"
#include "semmap/core/pose.hpp"
#include "semmap/occupancy/occupancy_mapper.hpp"

namespace semmap::occupancy {

class WaitingKeyframes {
 public:
  void add(std::int64_t stamp_ns, PointCloud cloud_sensor);
  // Moves every waiting cloud whose pose poses_map now holds into the mapper (add_keyframe, in
  // arrival order); returns how many. Those already in the mapper count towards their stamp's order.
  std::size_t place(const Trajectory& poses_map, OccupancyMapper& mapper);
  std::size_t size() const { return waiting_.size(); }
  bool empty() const { return waiting_.empty(); }

 private:
  std::multimap<std::int64_t, PointCloud> waiting_;  // by stamp; equal stamps in arrival order
};

}  // namespace semmap::occupancy
