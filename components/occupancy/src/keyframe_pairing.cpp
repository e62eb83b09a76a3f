#include "semmap/occupancy/keyframe_pairing.hpp"

#include <vector>

namespace semmap::occupancy {

void WaitingKeyframes::add(std::int64_t stamp_ns, PointCloud cloud_sensor) {
  waiting_.emplace(stamp_ns, std::move(cloud_sensor));  // after the others of its stamp
}

std::size_t WaitingKeyframes::place(const Trajectory& poses_map, OccupancyMapper& mapper) {
  std::map<std::int64_t, std::vector<const Eigen::Isometry3d*>> poses_of_stamp;
  for (const PoseStamped& p : poses_map) poses_of_stamp[p.stamp_ns].push_back(&p.T_frame_body);
  std::map<std::int64_t, std::size_t> mapped_of_stamp;
  for (const PoseStamped& p : mapper.keyframe_poses()) ++mapped_of_stamp[p.stamp_ns];
  std::size_t placed = 0;
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    const auto poses = poses_of_stamp.find(it->first);
    std::size_t& next = mapped_of_stamp[it->first];
    if (poses == poses_of_stamp.end() || next >= poses->second.size()) {
      ++it;
      continue;
    }
    mapper.add_keyframe(it->first, std::move(it->second), *poses->second[next]);
    ++next;
    ++placed;
    it = waiting_.erase(it);
  }
  return placed;
}

}  // namespace semmap::occupancy
