#pragma once
// Openness: a free-space signature of one scan, to go with the NDT histogram (docs/methods/places.md,
// "Openness"). The scan's returns at about the sensor's height are binned by azimuth around the
// sensor; each sector's nearest return is its free range, and the descriptor is the share of
// sectors whose free range falls in each range bin (a sector without a return is open: the last
// bin). In an aisle most sectors end at the racks within a few metres; beside a rack end some reach along
// the cross aisle; on open floor most reach far. Where the NDT histogram says what the scan sees
// (which shapes, how far), openness says how enclosed the sensor is: the kind of place, not what
// lies at the far end of it.
//
// A histogram over all sectors, so it does not depend on the heading at all (no dominant direction).

#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"
#include "semmap/core/point_cloud.hpp"

namespace semmap::places {

struct OpennessOptions {
  int azimuth_sectors = 72;           // sectors of 5 degrees around the sensor (count)
  double band_below_m = 0.5;          // m: returns from this far below the sensor origin ...
  double band_above_m = 0.5;          // m: ... to this far above count (not the floor, not the ceiling)
  double min_range_m = 0.3;           // m: nearer returns are the robot itself, not its surroundings
  // m: upper edges of the range bins; a last bin holds farther ranges and sectors without a return.
  std::vector<double> range_edges_m = {1.0, 1.5, 2.0, 3.0, 4.5, 7.0, 10.0, 15.0};

  std::optional<OptionError> Validate() const;
  int size() const { return static_cast<int>(range_edges_m.size()) + 1; }
};

// Shares of sectors per range bin (sum 1). Ranges are horizontal, from scan.sensor_origin, with z
// up in the sensor frame. NaN/inf points are ignored. Throws std::invalid_argument when
// options.Validate() fails.
Eigen::VectorXd openness_histogram(const PointCloud& scan_sensor, const OpennessOptions& options = {});

}  // namespace semmap::places
