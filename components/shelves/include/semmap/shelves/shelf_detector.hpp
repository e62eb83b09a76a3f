#pragma once
// Unsupervised rack and pick-slot detection in a 3D point-cloud map (seed §3.1):
//   the floor estimated (occupancy's RANSAC plane + tiles) and the points outside the pole band
//   h_min_m .. h_max_m above it removed; every point classified by its local shape
//   (shape_classification.hpp); pole points clustered at the radius r, clusters of fewer than m
//   points dropped; poles clustered again with the aisle width w_a, one segment per rack; racks
//   deeper than two pallets or with too few poles dropped; an oriented box per rack; pick-slots
//   of the pallet's size placed on its accessible long sides, bay by bay between the detected
//   poles (a gap of k pole spacings, where goods hid poles, is k bays).
// Beyond the seed: rack orientations are snapped to the dominant direction of the racks around
// them (a rack's own poles give a noisier yaw), and the pole spacing is estimated from the data
// when the site profile leaves it out.

#include <optional>
#include <string>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/shelves/shape_classification.hpp"

namespace semmap::shelves {

struct ShelfOptions {
  ShapeOptions shape;             // r (radius_m) and t_l (line_threshold)
  double voxel_m = 0.05;          // the map is voxel-filtered to this first (0: not)
  double h_min_m = 0.2;           // above the floor: poles are searched from here ...
  double h_max_m = 4.0;           // ... to here (rack tops, lights and the ceiling above)
  int min_pole_points = 5;        // m: smaller pole clusters are stray evidence
  double aisle_width_m = 2.2;     // w_a: poles nearer than this belong to one rack
  double pallet_along_m = 0.8;    // the pick-slot (pallet) size
  double pallet_depth_m = 1.2;
  double pole_width_m = 0.1;
  std::optional<double> pole_spacing_m;  // bay length; estimated from the poles when not given
  int min_rack_poles = 4;         // fewer: too small to be a rack
  double row_gap_m = 0.35;        // poles within this across the rack form one row
  double wall_clearance_m = 0.8;  // a face with structure within this beyond it is not accessible
  double snap_angle_rad = 0.26;   // 15 deg: racks this close to the dominant direction take it

  std::optional<OptionError> Validate() const;
};

struct RackDetection {
  std::string name;               // R01, R02, ... by position
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;           // the long axis, in (-pi/2, pi/2]
  double length_m = 0.0, depth_m = 0.0;
  bool double_sided = false;
  std::vector<std::string> accessible_sides;  // "left" (+v, to the left of yaw) and/or "right"
  std::vector<Eigen::Vector2d> poles_m;
  double pole_spacing_m = 0.0;
};

struct ShelfDetection {
  std::vector<PickSlot> slots;
  std::vector<RackDetection> racks;
  std::vector<Eigen::Vector2d> other_poles_m;  // pole clusters not in any rack (for the overlay)
  std::size_t points_in = 0, points_not_finite = 0, points_in_band = 0, pole_points = 0, poles = 0;
  double pole_spacing_m = 0.0;    // given or estimated
  std::vector<std::string> notes; // why the result is empty or thin, and what was dropped
  double time_ms = 0.0;
};

// Throws std::invalid_argument naming the field when options.Validate() fails.
ShelfDetection detect_shelves(const PointCloud& map_cloud, const ShelfOptions& options);

}  // namespace semmap::shelves
