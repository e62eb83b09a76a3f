#include "semmap/runtime/sample_checks.hpp"

#include <cmath>
#include <cstdint>

#include "semmap/core/format.hpp"
#include "semmap/core/robot_id.hpp"

namespace semmap::runtime {
namespace {

SampleCheck defect(std::string cause, std::string detail = {}) {
  return SampleDefect{std::move(cause), std::move(detail)};
}

std::string count_text(std::uint64_t count, std::uint64_t limit) {
  return std::to_string(count) + ", limit " + std::to_string(limit);
}

bool finite(double v) { return std::isfinite(v); }

SampleCheck check_robot_id(const std::string& id) {
  if (is_valid_robot_id(id)) return std::nullopt;
  return defect("robot_id is not 1 to 64 of A-Z a-z 0-9 _ -", "'" + printable(id, 40) + "'");
}

// Names end up in file names, CSV cells and log lines: bounded, and no control characters.
SampleCheck check_name(const char* field, const std::string& name) {
  if (name.size() > kMaxNameLength) {
    return defect(std::string(field) + " longer than " + std::to_string(kMaxNameLength) + " bytes",
                  std::to_string(name.size()));
  }
  for (char c : name) {
    if (static_cast<unsigned char>(c) < 0x20 || c == 0x7f) {
      return defect(std::string(field) + " holds a control character", "'" + printable(name, 40) + "'");
    }
  }
  return std::nullopt;
}

SampleCheck check_header(const std::string& robot_id, const msg::MessageHeader& header) {
  if (auto d = check_robot_id(robot_id)) return d;
  return check_name("header.frame_id", header.frame_id());
}

SampleCheck check_point(const char* field, double x, double y, double z = 0.0) {
  if (!finite(x) || !finite(y) || !finite(z)) return defect(std::string(field) + " is not finite");
  if (std::abs(x) > kMaxAbsCoordinate_m || std::abs(y) > kMaxAbsCoordinate_m || std::abs(z) > kMaxAbsCoordinate_m) {
    return defect(std::string(field) + " is farther than 1e7 m from the origin",
                  format_number(x) + ", " + format_number(y) + ", " + format_number(z));
  }
  return std::nullopt;
}

SampleCheck check_pose(const char* field, const msg::Pose3& pose) {
  const msg::Vector3& p = pose.position();
  if (auto d = check_point(field, p.x(), p.y(), p.z())) return d;
  const msg::Quaternion& q = pose.orientation();
  const double norm = std::sqrt(q.x() * q.x() + q.y() * q.y() + q.z() * q.z() + q.w() * q.w());
  // 1 % slack: a foreign writer may round; a zero or garbage quaternion is no rotation at all.
  if (!finite(norm) || std::abs(norm - 1.0) > 0.01) {
    return defect(std::string(field) + " orientation is not a unit quaternion", "norm " + format_number(norm));
  }
  return std::nullopt;
}

SampleCheck check_covariance(const msg::Covariance6& covariance) {
  for (double v : covariance.values()) {
    if (!finite(v)) return defect("covariance is not finite");
  }
  return std::nullopt;
}

SampleCheck check_count(const char* what, std::uint64_t count, std::uint64_t limit) {
  if (count <= limit) return std::nullopt;
  return defect(std::string("more ") + what + " than the limit", count_text(count, limit));
}

// A grid's geometry: width * height cells (no overflow: both are 32-bit), within the limit,
// matching the cells sent, a sane resolution and origin.
SampleCheck check_grid(const char* what, double resolution_m, std::uint32_t width, std::uint32_t height,
                       const msg::Pose3& origin, std::size_t cell_count, const ResourceLimits& limits) {
  const std::uint64_t cells = static_cast<std::uint64_t>(width) * height;
  if (auto d = check_count((std::string(what) + " cells").c_str(), cells, limits.max_grid_cells)) return d;
  if (cells != cell_count) {
    return defect(std::string(what) + " cell count is not width x height",
                  std::to_string(cell_count) + " cells for " + std::to_string(width) + " x " + std::to_string(height));
  }
  if (!finite(resolution_m) || resolution_m < kMinGridResolution_m || resolution_m > kMaxGridResolution_m) {
    return defect(std::string(what) + " resolution outside [0.001, 100] m", format_number(resolution_m));
  }
  return check_pose("origin", origin);
}

template <class Cells>
SampleCheck check_occupancy_values(const Cells& cells) {
  for (std::uint8_t v : cells) {
    if (v > 100 && v != 255) return defect("a cell is neither 0..100 nor 255 (unknown)", std::to_string(v));
  }
  return std::nullopt;
}

}  // namespace

SampleCheck check_sample(const msg::PointCloud& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (m.xyz().size() % 3 != 0) return defect("xyz is not a whole number of points", std::to_string(m.xyz().size()));
  const std::size_t points = m.xyz().size() / 3;
  if (auto d = check_count("points", points, limits.max_cloud_points)) return d;
  if (!m.intensity().empty() && m.intensity().size() != points) {
    return defect("intensity count is neither 0 nor the point count",
                  std::to_string(m.intensity().size()) + " for " + std::to_string(points) + " points");
  }
  const msg::Vector3& o = m.sensor_origin();
  if (auto d = check_point("sensor_origin", o.x(), o.y(), o.z())) return d;
  for (float v : m.xyz()) {
    if (!std::isfinite(v)) return defect("a point is not finite");
  }
  return std::nullopt;
}

SampleCheck check_sample(const msg::Trajectory& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_count("poses", m.poses().size(), limits.max_elements)) return d;
  for (const msg::PoseStamped& p : m.poses()) {
    if (auto d = check_pose("a pose", p.pose())) return d;
  }
  return std::nullopt;
}

SampleCheck check_sample(const msg::Keyframe& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_pose("pose", m.pose())) return d;
  if (auto d = check_covariance(m.covariance())) return d;
  // The embedded cloud belongs to the keyframe's robot; its own robot_id is not used.
  const msg::PointCloud& cloud = m.cloud();
  if (cloud.xyz().size() % 3 != 0) return defect("cloud xyz is not a whole number of points");
  if (auto d = check_count("cloud points", cloud.xyz().size() / 3, limits.max_cloud_points)) return d;
  if (!cloud.intensity().empty() && cloud.intensity().size() != cloud.xyz().size() / 3) {
    return defect("cloud intensity count is neither 0 nor the point count");
  }
  const msg::Vector3& o = cloud.sensor_origin();
  if (auto d = check_point("cloud sensor_origin", o.x(), o.y(), o.z())) return d;
  for (float v : cloud.xyz()) {
    if (!std::isfinite(v)) return defect("a cloud point is not finite");
  }
  return std::nullopt;
}

SampleCheck check_sample(const msg::Odometry& m, const ResourceLimits& /*limits*/) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_name("child_frame_id", m.child_frame_id())) return d;
  if (auto d = check_pose("pose", m.pose())) return d;
  return check_covariance(m.covariance());
}

SampleCheck check_sample(const msg::PeopleDetections& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_count("detections", m.detections().size(), limits.max_elements)) return d;
  for (const msg::PersonDetection& p : m.detections()) {
    if (auto d = check_point("a detection", p.x(), p.y())) return d;
    if (!(p.confidence() >= 0.0 && p.confidence() <= 1.0)) {
      return defect("a detection's confidence is outside [0, 1]", format_number(p.confidence()));
    }
  }
  return std::nullopt;
}

SampleCheck check_sample(const msg::OccupancyGrid& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_grid("grid", m.resolution_m(), m.width(), m.height(), m.origin(), m.cells().size(), limits)) {
    return d;
  }
  if (!finite(m.h_min_m()) || !finite(m.h_max_m()) || m.h_min_m() > m.h_max_m()) {
    return defect("height band is not finite or h_min_m > h_max_m");
  }
  return check_occupancy_values(m.cells());
}

SampleCheck check_sample(const msg::DeclutteredGrid& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_grid("grid", m.resolution_m(), m.width(), m.height(), m.origin(), m.cells().size(), limits)) {
    return d;
  }
  // NaN threshold is documented: nothing was scored. An infinite one is not.
  if (std::isinf(m.threshold())) return defect("threshold is infinite");
  if (auto d = check_count("directions", m.directions_rad().size(), 360)) return d;
  for (double d : m.directions_rad()) {
    if (!finite(d)) return defect("a direction is not finite");
  }
  return check_occupancy_values(m.cells());
}

SampleCheck check_sample(const msg::PickSlots& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_name("site", m.site())) return d;
  if (auto d = check_count("slots", m.slots().size(), limits.max_elements)) return d;
  if (auto d = check_count("racks", m.racks().size(), limits.max_elements)) return d;
  for (const msg::PickSlot& s : m.slots()) {
    if (auto d = check_name("a slot id", s.id())) return d;
    if (auto d = check_name("a slot's rack", s.rack())) return d;
    if (auto d = check_name("a slot's side", s.side())) return d;
    if (auto d = check_point("a slot", s.x(), s.y(), s.z())) return d;
    if (!finite(s.yaw()) || !finite(s.along()) || !finite(s.depth()) || !finite(s.score())) {
      return defect("a slot's yaw, extent or score is not finite");
    }
  }
  for (const msg::Rack& r : m.racks()) {
    if (auto d = check_name("a rack name", r.name())) return d;
    if (auto d = check_point("a rack centre", r.center_x(), r.center_y())) return d;
    if (!finite(r.yaw()) || !finite(r.length()) || !finite(r.depth()) || !finite(r.pole_spacing())) {
      return defect("a rack's yaw or extent is not finite");
    }
  }
  return std::nullopt;
}

SampleCheck check_sample(const msg::FlowMap& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (!finite(m.grid()) || m.grid() <= 0.0 || !finite(m.radius()) || m.radius() <= 0.0) {
    return defect("grid or radius is not a finite number > 0");
  }
  if (auto d = check_count("locations", m.locations().size(), limits.max_elements)) return d;
  std::uint64_t components = 0;
  for (const msg::FlowLocation& l : m.locations()) {
    if (auto d = check_point("a location", l.x(), l.y())) return d;
    if (!finite(l.p()) || !finite(l.q())) return defect("a location's p or q is not finite");
    components += l.components().size();
    for (const msg::FlowComponent& c : l.components()) {
      if (!finite(c.weight()) || !finite(c.heading()) || !finite(c.speed()) || !finite(c.cov_heading_heading()) ||
          !finite(c.cov_heading_speed()) || !finite(c.cov_speed_speed())) {
        return defect("a flow component is not finite");
      }
    }
  }
  return check_count("flow components", components, limits.max_elements);
}

SampleCheck check_sample(const msg::StorageRegions& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_grid("mask", m.resolution_m(), m.width(), m.height(), m.origin(), m.mask().size(), limits)) {
    return d;
  }
  if (auto d = check_count("regions", m.regions().size(), limits.max_elements)) return d;
  if (auto d = check_count("busy locations", m.busy_locations().size(), limits.max_elements)) return d;
  std::uint64_t vertices = 0;
  for (const msg::StorageRegion& r : m.regions()) {
    vertices += r.polygon().size();
    if (auto d = check_point("a region centroid", r.centroid().x(), r.centroid().y())) return d;
    for (const msg::Point2& p : r.polygon()) {
      if (auto d = check_point("a polygon vertex", p.x(), p.y())) return d;
    }
  }
  for (const msg::Point2& p : m.busy_locations()) {
    if (auto d = check_point("a busy location", p.x(), p.y())) return d;
  }
  return check_count("polygon vertices", vertices, limits.max_elements);
}

SampleCheck check_sample(const msg::PlaceCategories& m, const ResourceLimits& limits) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_count("scans", m.scans().size(), limits.max_elements)) return d;
  if (auto d = check_count("category sizes", m.category_sizes().size(), limits.max_elements)) return d;
  for (const msg::PlaceScan& s : m.scans()) {
    // A binary hierarchy deeper than 64 levels cannot come from any scan count semmap handles.
    if (s.path().size() > 64) return defect("a scan's hierarchy path is longer than 64", std::to_string(s.path().size()));
    if (s.category() < 0 || static_cast<std::uint64_t>(s.category()) >= m.category_count()) {
      return defect("a scan's category is outside [0, category_count)", std::to_string(s.category()));
    }
  }
  return std::nullopt;
}

SampleCheck check_sample(const msg::Status& m, const ResourceLimits& /*limits*/) {
  if (auto d = check_header(m.robot_id(), m.header())) return d;
  if (auto d = check_name("component_name", m.component_name())) return d;
  if (auto d = check_name("type", m.type())) return d;
  if (m.message().size() > kMaxStatusMessageLength) {
    return defect("message longer than 4096 bytes", std::to_string(m.message().size()));
  }
  return std::nullopt;
}

SampleCheck check_sample(const msg::RobotClaim& m, const ResourceLimits& /*limits*/) {
  if (auto d = check_robot_id(m.robot_id())) return d;
  if (auto d = check_name("component_name", m.component_name())) return d;
  if (auto d = check_name("claimant", m.claimant())) return d;
  if (auto d = check_name("host", m.host())) return d;
  // The config is a path: bounded, printed through printable().
  if (m.config().size() > 4096) return defect("config longer than 4096 bytes");
  return std::nullopt;
}

}  // namespace semmap::runtime
