#pragma once
// The one primitive the simulated world is made of: an upright box (rotated about z only).
// Walls, rack poles and beams, pallets, clutter and people are all boxes; the floor is the plane z = 0.

#include <cstdint>

#include <Eigen/Core>

namespace semmap::sim {

// What a box is, for ground-truth labels of lidar points.
enum class SurfaceLabel : std::uint8_t {
  kFloor = 0,
  kWall = 1,
  kRackPole = 2,
  kRackBeam = 3,
  kPallet = 4,      // pallets and goods on the racks or on the floor
  kPoleLike = 5,    // columns, machinery legs, conveyor supports, signs: pole-like but not a rack
  kClutter = 6,     // trucks, machines, other structure
  kPerson = 7,
};

struct Box {
  Eigen::Vector3d center_m = Eigen::Vector3d::Zero();      // map frame
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Ones();   // along the box's own x, y, z
  double yaw_rad = 0.0;                                     // rotation of the box's x axis about map z
  SurfaceLabel label = SurfaceLabel::kClutter;
};

}  // namespace semmap::sim
