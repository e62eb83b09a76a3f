#pragma once
// One pallet place on an accessible side of a rack (detection and the simulator's ground truth).

#include <string>

#include <Eigen/Core>

namespace semmap {

struct PickSlot {
  std::string id;
  std::string rack;
  std::string side;
  int bay = 0;
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();
  double yaw_rad = 0.0;
  double along_m = 0.8;
  double depth_m = 1.2;
  bool in_production = true;
  double score = 1.0;
};

}  // namespace semmap
