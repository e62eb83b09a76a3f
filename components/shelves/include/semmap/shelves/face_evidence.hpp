#pragma once
// What the map shows beyond one long face of a rack, as shares of the face's length: sampled one
// step per band cell along the face, each step looking along the strip of cells straight out from
// it. The detector decides from these which faces are open (shelf_detector.cpp, step 4).

#include <Eigen/Core>

#include "semmap/shelves/band_cells.hpp"

namespace semmap::shelves {

// A rack's long face: the line v = v_face_m across the rack's frame (origin, yaw), from u_lo_m to
// u_hi_m along it; sign (+1 or -1) points away from the rack.
struct FaceLine {
  Eigen::Vector2d origin_m = Eigen::Vector2d::Zero();
  double yaw_rad = 0.0;
  double v_face_m = 0.0;
  double sign = 1.0;
  double u_lo_m = 0.0, u_hi_m = 0.0;
};

class FaceEvidence {
 public:
  // band: cells with structure in the band; floor: cells with floor points; cell_m: their size.
  // The references must outlive the object.
  FaceEvidence(const BandCells& band, const BandCells& floor, double cell_m, double wall_clearance_m, double free_strip_m);

  // Structure 0.25 m to wall_clearance_m beyond the face. A wall there covers nearly all of it;
  // clutter, people caught in the map and ghosts of a slightly misaligned pass cover patches.
  double blocked_share(const FaceLine& face) const;
  // Floor points and nothing in the band over 70 % of the strip that starts 0.3 m out and is
  // free_strip_m long. Behind a single rack against a wall, the wall and the floor the rack hides
  // are not free; an aisle is.
  double free_share(const FaceLine& face) const;
  // Anything at all (floor or structure) within 6 m beyond the face. Nothing is outside the
  // building, a wall row taken into a rack; an aisle the robot never drove shows the next rack or
  // the floor somewhere along it.
  double seen_share(const FaceLine& face) const;

 private:
  // The share of the face's steps at which the strip of cells from_m to to_m beyond it passes
  // `passes` (the strip's points, nearest first).
  template <typename Passes>
  double share(const FaceLine& face, double from_m, double to_m, const Passes& passes) const;

  const BandCells& band_;
  const BandCells& floor_;
  double cell_m_;
  double wall_clearance_m_;
  double free_strip_m_;
};

}  // namespace semmap::shelves
