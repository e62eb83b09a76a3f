#include "semmap/storage/robot_paths.hpp"

namespace semmap::storage {

std::vector<RobotPath> robot_paths(const std::vector<Eigen::Vector2d>& positions_m, double max_step_m) {
  std::vector<RobotPath> paths;
  for (const Eigen::Vector2d& p : positions_m) {
    RobotPath* nearest = nullptr;
    double nearest_m = max_step_m;
    for (RobotPath& path : paths) {
      const double d = (path.back() - p).norm();
      if (d <= nearest_m) {
        nearest_m = d;
        nearest = &path;
      }
    }
    if (nearest != nullptr) {
      nearest->push_back(p);
    } else {
      paths.push_back({p});
    }
  }
  return paths;
}

}  // namespace semmap::storage
