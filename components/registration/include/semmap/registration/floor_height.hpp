#pragma once
// The floor under a 3D lidar, found in its own scan. A spinning lidar draws rings on a flat floor
// that move with the sensor: matched against the rings of an earlier scan they pull the pose back
// to where that scan was taken, and carry no horizontal information about the robot's motion.
// NDT cells on the floor are therefore made to constrain height, roll and pitch only
// (NdtGridOptions::floor_z_m).

#include <optional>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"

namespace semmap {

struct FloorHeightOptions {
  double min_depth_below_sensor_m = 0.3;  // m, only points this far below the sensor vote
  double bin_m = 0.05;                    // m, height histogram bin
  double min_share = 0.2;                 // the fullest bin must hold this share of the voters
  int min_points = 50;                    // fewer voters: no floor (count)
  std::optional<OptionError> Validate() const;
};

// The floor's height in the scan's frame (m, negative below the sensor): the centre of the most
// common height among the points below the sensor, refined to their mean within one bin; nullopt
// when too few points lie below the sensor or no height dominates (a tilted sensor, stairs, a
// scan without floor returns).
std::optional<double> estimate_floor_z(const PointCloud& scan, const FloorHeightOptions& options = {});

}  // namespace semmap
