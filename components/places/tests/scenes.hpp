#pragma once
// Synthetic scans for the places tests: points on planes in the sensor frame (sensor at the origin,
// 1.2 m above the floor), sampled on a regular grid with a small deterministic jitter.

#include <cmath>

#include <Eigen/Geometry>

#include "semmap/core/point_cloud.hpp"

namespace semmap::places::testing {

// Adds the rectangle origin + s * u + t * v, s, t in [0, 1], sampled every step_m.
inline void add_plane(PointCloud& cloud, const Eigen::Vector3d& origin, const Eigen::Vector3d& u, const Eigen::Vector3d& v,
                      double step_m = 0.1) {
  const int nu = static_cast<int>(u.norm() / step_m), nv = static_cast<int>(v.norm() / step_m);
  const Eigen::Vector3d normal = u.cross(v).normalized();
  for (int i = 0; i <= nu; ++i) {
    for (int j = 0; j <= nv; ++j) {
      const double jitter = 0.002 * std::sin(12.9898 * i + 78.233 * j);  // 2 mm: a plane stays planar
      const Eigen::Vector3d p = origin + u * (double(i) / nu) + v * (double(j) / nv) + normal * jitter;
      cloud.points.push_back(p.cast<float>());
    }
  }
}

// An aisle: floor and two racks' faces 1.5 m either side, along x, 30 m long.
inline PointCloud aisle_scan() {
  PointCloud c;
  add_plane(c, {-15, -1.5, -1.2}, {30, 0, 0}, {0, 3, 0});
  add_plane(c, {-15, -1.5, -1.2}, {30, 0, 0}, {0, 0, 4});
  add_plane(c, {-15, 1.5, -1.2}, {30, 0, 0}, {0, 0, 4});
  return c;
}

// An open hall: a large floor and one far wall 14 m ahead.
inline PointCloud hall_scan() {
  PointCloud c;
  add_plane(c, {-15, -15, -1.2}, {30, 0, 0}, {0, 30, 0}, 0.2);
  add_plane(c, {14, -15, -1.2}, {0, 30, 0}, {0, 0, 6});
  return c;
}

// The end of an aisle: floor, two 15 m rack faces 1.5 m either side along x and an 8 m cross wall
// closing the aisle 11.7 m ahead: walls in two perpendicular directions, more along x than across.
// The edges are off the 1 m cell grid: a row of points exactly on a cell face would jump between
// cells on the float rounding of a turn (real scans have no such rows).
inline PointCloud aisle_end_scan() {
  PointCloud c;
  add_plane(c, {-3.3, -4.3, -1.2}, {15, 0, 0}, {0, 8, 0}, 0.2);
  add_plane(c, {-3.3, -1.5, -1.2}, {15, 0, 0}, {0, 0, 4});
  add_plane(c, {-3.3, 1.5, -1.2}, {15, 0, 0}, {0, 0, 4});
  add_plane(c, {11.7, -4.3, -1.2}, {0, 8, 0}, {0, 0, 4});
  return c;
}

inline PointCloud rotated(const PointCloud& scan, double yaw_rad) {
  PointCloud out = scan;
  const Eigen::Matrix3f r = Eigen::AngleAxisf(static_cast<float>(yaw_rad), Eigen::Vector3f::UnitZ()).toRotationMatrix();
  for (Eigen::Vector3f& p : out.points) p = r * p;
  return out;
}

}  // namespace semmap::places::testing
