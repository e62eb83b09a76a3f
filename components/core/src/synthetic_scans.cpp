#include "semmap/core/synthetic_scans.hpp"

#include <cmath>
#include <limits>

#include "semmap/core/format.hpp"

namespace semmap {
namespace {

struct Box {
  Eigen::Vector3d min, max;
};

// Slab test: distance along the unit ray to the first intersection with the box, if any.
std::optional<double> intersect(const Box& box, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir) {
  double t_near = 0.0, t_far = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    if (std::abs(dir[a]) < 1e-12) {
      if (origin[a] < box.min[a] || origin[a] > box.max[a]) return std::nullopt;
      continue;
    }
    double t0 = (box.min[a] - origin[a]) / dir[a];
    double t1 = (box.max[a] - origin[a]) / dir[a];
    if (t0 > t1) std::swap(t0, t1);
    t_near = std::max(t_near, t0);
    t_far = std::min(t_far, t1);
    if (t_near > t_far) return std::nullopt;
  }
  return t_near > 1e-9 ? std::optional<double>(t_near) : std::nullopt;
}

std::vector<Box> room_boxes(const SyntheticScanOptions& o) {
  const double L = o.room_length_m, W = o.room_width_m, H = o.wall_height_m, t = 0.2;
  std::vector<Box> boxes = {
      {{-t, -t, -t}, {L + t, W + t, 0.0}},  // floor
      {{-t, -t, 0.0}, {0.0, W + t, H}},     // walls
      {{L, -t, 0.0}, {L + t, W + t, H}},
      {{-t, -t, 0.0}, {L + t, 0.0, H}},
      {{-t, W, 0.0}, {L + t, W + t, H}},
  };
  const double half = o.pillar_width_m / 2;
  for (double x = o.pillar_spacing_m; x < L - 0.5; x += o.pillar_spacing_m) {
    for (double y : {1.0, W - 1.0}) {
      boxes.push_back({{x - half, y - half, 0.0}, {x + half, y + half, H}});
    }
  }
  return boxes;
}

}  // namespace

std::optional<OptionError> SyntheticScanOptions::Validate() const {
  if (auto e = require_positive("scan_count", scan_count)) return e;
  if (auto e = require_positive("room_length_m", room_length_m)) return e;
  if (auto e = require_positive("room_width_m", room_width_m)) return e;
  if (auto e = require_positive("wall_height_m", wall_height_m)) return e;
  if (auto e = require_positive("pillar_spacing_m", pillar_spacing_m)) return e;
  if (auto e = require_in_range("pillar_width_m", pillar_width_m, 0.01, 1.0)) return e;
  if (auto e = require_in_range("sensor_height_m", sensor_height_m, 0.05, wall_height_m - 0.05)) return e;
  if (auto e = require_non_negative("speed_mps", speed_mps)) return e;
  if (auto e = require_positive("scan_rate_hz", scan_rate_hz)) return e;
  if (auto e = require_in_range("rings", rings, 1, 128)) return e;
  if (auto e = require_in_range("vertical_fov_deg", vertical_fov_deg, 0.0, 90.0)) return e;
  if (auto e = require_in_range("points_per_ring", points_per_ring, 1, 10000)) return e;
  if (auto e = require_positive("max_range_m", max_range_m)) return e;
  const double travelled = speed_mps * (scan_count - 1) / scan_rate_hz;
  if (1.0 + travelled > room_length_m - 1.0) {
    return OptionError{"scan_count", "the route (" + format_number(travelled) +
                                         " m at speed_mps / scan_rate_hz per scan) leaves the room"};
  }
  return std::nullopt;
}

SyntheticSequence make_synthetic_sequence(const SyntheticScanOptions& o) {
  const std::vector<Box> boxes = room_boxes(o);
  SyntheticSequence sequence;
  const double y_route = o.room_width_m / 2 + 0.25;  // off-centre so left and right differ
  for (int s = 0; s < o.scan_count; ++s) {
    PoseStamped pose;
    pose.stamp_ns = o.start_stamp_ns + static_cast<std::int64_t>(std::llround(s * 1e9 / o.scan_rate_hz));
    const double x = 1.0 + o.speed_mps * s / o.scan_rate_hz;
    const double yaw = 0.02 * s;  // a slow turn, so registration has rotation to find
    pose.T_frame_body = Eigen::Translation3d(x, y_route, o.sensor_height_m) *
                        Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ());
    const Eigen::Vector3d origin = pose.T_frame_body.translation();
    const Eigen::Matrix3d R = pose.T_frame_body.rotation();

    PointCloud scan;
    scan.frame_id = "sensor";
    scan.stamp_ns = pose.stamp_ns;
    scan.seq = static_cast<std::uint64_t>(s);
    scan.points.reserve(static_cast<std::size_t>(o.rings * o.points_per_ring));
    scan.intensity.reserve(scan.points.capacity());
    for (int ring = 0; ring < o.rings; ++ring) {
      const double elevation = o.rings == 1 ? 0.0
                                            : (-o.vertical_fov_deg / 2 + o.vertical_fov_deg * ring / (o.rings - 1)) *
                                                  M_PI / 180.0;
      for (int k = 0; k < o.points_per_ring; ++k) {
        const double azimuth = 2 * M_PI * k / o.points_per_ring;
        const Eigen::Vector3d dir_sensor(std::cos(elevation) * std::cos(azimuth),
                                         std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
        const Eigen::Vector3d dir_map = R * dir_sensor;
        double best = o.max_range_m;
        bool hit = false;
        for (const Box& box : boxes) {
          if (auto t = intersect(box, origin, dir_map); t && *t < best) {
            best = *t;
            hit = true;
          }
        }
        if (!hit) continue;
        scan.points.push_back((dir_sensor * best).cast<float>());
        scan.intensity.push_back(static_cast<float>(ring));
      }
    }
    sequence.scans.push_back(std::move(scan));
    sequence.T_map_sensor.push_back(pose);
  }
  return sequence;
}

}  // namespace semmap
