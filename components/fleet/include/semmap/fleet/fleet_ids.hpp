#pragma once
// Fleet-unique keyframe ids: robot index * stride + the robot's own keyframe id (ids count from 0
// per robot, so robot 0's keyframe 7 is 7 and robot 1's is stride + 7).

#include <cstddef>
#include <cstdint>
#include <utility>

namespace semmap::fleet {

class FleetIdScheme {
 public:
  // Throws std::invalid_argument for a stride of 0.
  explicit FleetIdScheme(std::uint64_t stride);
  // Throws std::out_of_range when the robot's id does not fit below the stride or the result
  // overflows (the fleet would otherwise give two keyframes one id).
  std::uint64_t fleet_id(std::size_t robot_index, std::uint64_t robot_keyframe_id) const;
  // (robot index, the robot's keyframe id) of a fleet id.
  std::pair<std::size_t, std::uint64_t> split(std::uint64_t fleet_id) const;
  std::uint64_t stride() const { return stride_; }

 private:
  std::uint64_t stride_;
};

}  // namespace semmap::fleet
