#pragma once
// Unsupervised rack and pick-slot detection in a 3D point-cloud map (seed §3.1;
// docs/methods/shelves.md): poles (pole_detection.hpp) grouped into racks, one segment per rack,
// along the warehouse's dominant direction; racks deeper than two pallets or with too few poles
// dropped; each rack's bays from the lattice its poles stand on (bay_lattice.hpp), so that poles
// hidden by goods are inferred and pole-like things beside a rack are not bays; an oriented box
// per rack; pick-slots of the pallet's size on its accessible long sides, bay by bay.
// Beyond the seed: rack orientations snapped to the dominant direction of the poles (a rack's own
// few poles give a noisier yaw), the pole spacing per rack and w_a estimated from the data when
// the site profile leaves them out.

#include <optional>
#include <string>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/point_cloud.hpp"
#include "semmap/shelves/bay_lattice.hpp"
#include "semmap/shelves/pole_detection.hpp"

namespace semmap::shelves {

struct ShelfOptions {
  PoleOptions poles;              // floor, band, shape (r, t_l), m
  BayLatticeOptions lattice;      // spacing search and the tolerance of a pole on the lattice
  double voxel_m = 0.1;           // the map is voxel-filtered to this first (0: not): the resolution of semmap's map
  std::optional<double> aisle_width_m;   // w_a: the longest gap along a rack between seen poles; estimated when not given
  std::optional<double> pole_spacing_m;  // the bay length; estimated per rack when not given
  double pallet_along_m = 0.8;    // the pick-slot (pallet) size
  double pallet_depth_m = 1.2;
  double pole_width_m = 0.1;
  double min_pallet_clearance_m = 0.075;  // a bay is at least a pallet, a pole and this on each side (FEM 10.3.01)
  double min_pole_height_m = 2.0; // a rack pole spans at least this much of the band (most goods edges do not)
  int min_rack_poles = 4;         // fewer: too small to be a rack
  double row_gap_m = 0.35;        // poles within this across the rack form one row
  int max_inferred_end_bays = 2;  // bays added at a rack's end where its structure runs on past the last pole seen
  double max_structure_gap_m = 1.0;  // "runs on": no stretch longer than this without structure (an aisle is wider)
  double max_bridge_m = 12.0;     // poles of one row further apart than w_a still link, up to this, where the
                                  // rack's structure runs on between them (goods hid the poles between)
  double wall_clearance_m = 0.8;  // a face with structure within this beyond it is not accessible ...
  double blocked_face_share = 0.8;  // ... when the structure runs along this share of its length (a wall)
  // A face is open only where free floor was seen along it: floor points and nothing in the band,
  // over most (kFreeStripShare) of a strip beyond the face that starts 0.3 m out and is an
  // aisle's width (w_a, at most max_free_strip_m) long, along at least this share of the face's length.
  double open_face_free_share = 0.5;
  double max_free_strip_m = 1.5;
  double snap_angle_rad = 0.26;   // 15 deg: racks this close to the dominant direction take it
  // A rack's load beams run the whole bay between its uprights, so the band's top view is unbroken
  // along an outer row of nearly every bay. Block stacks stand apart (their corners pass as poles)
  // and a pole group across open floor has gaps: fewer unbroken bays than this share, no rack.
  double min_beam_share = 0.75;

  std::optional<OptionError> Validate() const;
};

struct RackDetection {
  std::string name;               // R01, R02, ... in order of position (y, then x)
  Eigen::Vector2d center_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;           // the long axis, in (-pi/2, pi/2]
  double length_m = 0.0, depth_m = 0.0;
  bool double_sided = false;
  std::vector<std::string> accessible_sides;  // "left" (+v, to the left of yaw) and/or "right"
  std::vector<Eigen::Vector2d> poles_m;       // the poles on its lattice
  double pole_spacing_m = 0.0;
  int bays = 0;
  double beam_share = 0.0;  // share of its bays with the band unbroken along an outer row (load beams)
};

struct ShelfDetection {
  std::vector<PickSlot> slots;
  std::vector<RackDetection> racks;
  std::vector<Eigen::Vector2d> other_poles_m;  // pole clusters not in any rack (for the overlay)
  std::size_t points_in = 0, points_not_finite = 0, points_in_band = 0, pole_points = 0, poles = 0;
  double pole_spacing_m = 0.0;    // the most common bay length, given or estimated
  double aisle_width_m = 0.0;     // w_a, given or estimated
  std::vector<Eigen::Vector2f> band_cells_m;  // centres of the band_cell_m cells with band points (overlay)
  double band_cell_m = 0.1;
  std::vector<std::string> notes; // why the result is empty or thin, and what was dropped
  double time_ms = 0.0;
};

// Throws std::invalid_argument naming the field when options.Validate() fails.
ShelfDetection detect_shelves(const PointCloud& map_cloud, const ShelfOptions& options);

}  // namespace semmap::shelves
