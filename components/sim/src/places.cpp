#include "semmap/sim/places.hpp"

#include <cmath>

namespace semmap::sim {

PlaceLabel place_label(const BuiltWorld& world, const Eigen::Vector2d& p, double aisle_reach_m, double border_m) {
  PlaceLabel label;
  for (const Region& r : world.world.regions) {
    if ((p.array() >= r.min_m.array()).all() && (p.array() <= r.max_m.array()).all()) {
      label.region = r.name;
      break;
    }
  }
  label.aisle = "out_of_aisle";
  for (const RackLane& rack : world.world.racks) {
    const Eigen::Vector2d d = p - rack.origin_m;
    const double u = std::cos(rack.yaw_rad) * d.x() + std::sin(rack.yaw_rad) * d.y();
    const double v = -std::sin(rack.yaw_rad) * d.x() + std::cos(rack.yaw_rad) * d.y();
    const double half_depth = rack.depth_m() / 2;
    const bool beside_open_face = (v > half_depth && (rack.double_sided || rack.open_side == "left")) ||
                                  (v < -half_depth && (rack.double_sided || rack.open_side == "right"));
    const double lateral = std::abs(v) - half_depth;
    if (u >= 0 && u <= rack.length_m() && beside_open_face && lateral <= aisle_reach_m) {
      label.aisle = "in_aisle";
      return label;
    }
    const bool past_end = (u < 0 && u >= -border_m) || (u > rack.length_m() && u <= rack.length_m() + border_m);
    if (past_end && std::abs(v) <= half_depth + aisle_reach_m) label.aisle = "border";
  }
  return label;
}

}  // namespace semmap::sim
