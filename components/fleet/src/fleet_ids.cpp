#include "semmap/fleet/fleet_ids.hpp"

#include <limits>
#include <stdexcept>
#include <string>

namespace semmap::fleet {

FleetIdScheme::FleetIdScheme(std::uint64_t stride) : stride_(stride) {
  if (stride_ == 0) throw std::invalid_argument("fleet id stride must be > 0");
}

std::uint64_t FleetIdScheme::fleet_id(std::size_t robot_index, std::uint64_t robot_keyframe_id) const {
  if (robot_keyframe_id >= stride_) {
    throw std::out_of_range("keyframe id " + std::to_string(robot_keyframe_id) + " of robot index " +
                            std::to_string(robot_index) + " does not fit below the fleet id stride " +
                            std::to_string(stride_) + " (raise id_stride)");
  }
  const std::uint64_t index = robot_index;
  if (index > (std::numeric_limits<std::uint64_t>::max() - robot_keyframe_id) / stride_) {
    throw std::out_of_range("fleet id of robot index " + std::to_string(robot_index) + " overflows 64 bits");
  }
  return index * stride_ + robot_keyframe_id;
}

std::pair<std::size_t, std::uint64_t> FleetIdScheme::split(std::uint64_t fleet_id) const {
  return {static_cast<std::size_t>(fleet_id / stride_), fleet_id % stride_};
}

}  // namespace semmap::fleet
