#pragma once
// Ray casting against a static set of boxes (through a bounding-volume hierarchy) plus a few
// moving boxes (people, tested one by one) and the floor plane z = 0.
//
// What counts as a hit (cast() and cast_many()):
// - A box is hit where the ray ENTERS it (its front face), at the entry distance t, and only when
//   min_range_m < t <= max_range_m. The exit (back face) is never a hit: a ray whose origin is
//   inside a box (or on its surface) reports nothing from that box and passes through it, and so
//   does a ray that enters a box within min_range_m. A min_range_m below 0 acts as 0.
// - Boxes are closed: a ray running exactly along a face (grazing) hits it.
// - The floor z = 0 is seen from above only: a ray from z > 0 pointing down (dz < 0) hits it at
//   t = -oz / dz; rays from below the floor never hit it.
// - Exact ties in distance go to static boxes before dynamic boxes before the floor, and among
//   boxes of one kind to the lower index, so the result does not depend on the hierarchy.
//
// The hierarchy: a flat array of nodes over the boxes' world (map-frame) bounding boxes, split by a
// binned surface-area heuristic over the bounding-box centres, leaves of at most 4 boxes. A yawed
// box is then tested exactly, in its own frame. Casting does not allocate.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <span>
#include <vector>

#include <Eigen/Core>

#include "semmap/sim/box.hpp"

namespace semmap::sim {

struct RayHit {
  double range_m = 0.0;        // distance from the origin along the unit direction
  SurfaceLabel label = SurfaceLabel::kFloor;
  int box_index = -1;          // index of the box hit (static or dynamic, see `dynamic`); -1 for the floor
  bool dynamic = false;        // true when a dynamic box was hit (box_index is then its index in that span)
};

class Raycaster {
 public:
  // Builds the hierarchy; boxes are copied.
  explicit Raycaster(std::vector<Box> static_boxes, bool with_floor = true);
  ~Raycaster();
  Raycaster(const Raycaster&);
  Raycaster(Raycaster&&) noexcept;
  Raycaster& operator=(const Raycaster&);
  Raycaster& operator=(Raycaster&&) noexcept;

  // The nearest hit within (min_range_m, max_range_m], if any (rules above). `direction` must be
  // unit length.
  std::optional<RayHit> cast(const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction, double min_range_m,
                             double max_range_m, std::span<const Box> dynamic_boxes = {}) const;

  // cast() for many directions from one origin (a lidar scan): hits[i] is the result for
  // directions[i]. `hits` must have directions.size() elements.
  void cast_many(const Eigen::Vector3d& origin_m, std::span<const Eigen::Vector3d> directions, double min_range_m,
                 double max_range_m, std::span<std::optional<RayHit>> hits,
                 std::span<const Box> dynamic_boxes = {}) const;

  const std::vector<Box>& boxes() const { return boxes_; }
  bool with_floor() const { return with_floor_; }
  // Nodes of the hierarchy (0 when there are no static boxes).
  std::size_t node_count() const;

  // Implementation types, complete only in raycaster.cpp.
  struct Node;        // a node of the hierarchy
  struct PackedBox;   // a box in leaf order, with its yaw's cosine and sine

 private:
  std::vector<Box> boxes_;
  std::vector<Node> nodes_;
  std::vector<PackedBox> packed_;  // the boxes in leaf order
  bool with_floor_;
};

// Slab test of a ray against one upright box; the distance to the entry point (or to the exit
// when the origin is inside), if the ray meets the box within (0, max_range_m]. Rays parallel to a
// face are handled without divisions by zero (a ray along a face meets the box).
std::optional<double> intersect_box(const Box& box, const Eigen::Vector3d& origin_m, const Eigen::Vector3d& direction,
                                    double max_range_m);

}  // namespace semmap::sim
