#include "semmap/runtime/convert.hpp"

#include <cmath>
#include <cstring>
#include <set>
#include <stdexcept>

namespace semmap::runtime {

msg::Pose3 to_msg(const Eigen::Isometry3d& T) {
  msg::Pose3 pose;
  pose.position().x(T.translation().x());
  pose.position().y(T.translation().y());
  pose.position().z(T.translation().z());
  const Eigen::Quaterniond q(T.rotation());
  pose.orientation().x(q.x());
  pose.orientation().y(q.y());
  pose.orientation().z(q.z());
  pose.orientation().w(q.w());
  return pose;
}

Eigen::Isometry3d from_msg(const msg::Pose3& pose) {
  const auto& q = pose.orientation();
  Eigen::Quaterniond rotation(q.w(), q.x(), q.y(), q.z());
  if (rotation.norm() < 1e-9) throw std::invalid_argument("Pose3 with a zero quaternion");
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = rotation.normalized().toRotationMatrix();
  T.translation() = Eigen::Vector3d(pose.position().x(), pose.position().y(), pose.position().z());
  return T;
}

msg::Covariance6 to_msg(const Covariance6& covariance) {
  msg::Covariance6 out;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out.values()[static_cast<std::size_t>(6 * r + c)] = covariance(r, c);
  }
  return out;
}

Covariance6 from_msg(const msg::Covariance6& covariance) {
  Covariance6 out;
  for (int r = 0; r < 6; ++r) {
    for (int c = 0; c < 6; ++c) out(r, c) = covariance.values()[static_cast<std::size_t>(6 * r + c)];
  }
  return out;
}

void to_msg(const PointCloud& cloud, const std::string& robot_id, msg::PointCloud& out) {
  if (!cloud.is_consistent()) throw std::invalid_argument("point cloud with an intensity count that differs from its point count");
  out.robot_id(robot_id);
  out.header().stamp_ns(cloud.stamp_ns);
  out.header().frame_id(cloud.frame_id);
  out.seq(cloud.seq);
  out.sensor_origin().x(cloud.sensor_origin.x());
  out.sensor_origin().y(cloud.sensor_origin.y());
  out.sensor_origin().z(cloud.sensor_origin.z());
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float), "points must be packed xyz");
  out.xyz().resize(3 * cloud.size());
  if (!cloud.empty()) std::memcpy(out.xyz().data(), cloud.points.data(), 3 * cloud.size() * sizeof(float));
  out.intensity() = cloud.intensity;
}

PointCloud from_msg(const msg::PointCloud& in) {
  if (in.xyz().size() % 3 != 0) throw std::invalid_argument("PointCloud.xyz length is not a multiple of 3");
  const std::size_t n = in.xyz().size() / 3;
  if (!in.intensity().empty() && in.intensity().size() != n) {
    throw std::invalid_argument("PointCloud.intensity length differs from the number of points");
  }
  PointCloud cloud;
  cloud.frame_id = in.header().frame_id();
  cloud.stamp_ns = in.header().stamp_ns();
  cloud.seq = in.seq();
  cloud.sensor_origin = Eigen::Vector3d(in.sensor_origin().x(), in.sensor_origin().y(), in.sensor_origin().z());
  cloud.points.resize(n);
  if (n > 0) std::memcpy(static_cast<void*>(cloud.points.data()), in.xyz().data(), 3 * n * sizeof(float));
  cloud.intensity = in.intensity();
  return cloud;
}

msg::Trajectory to_msg(const Trajectory& trajectory, const std::string& robot_id, const std::string& frame_id,
                       std::int64_t stamp_ns) {
  msg::Trajectory out;
  out.robot_id(robot_id);
  out.header().stamp_ns(stamp_ns);
  out.header().frame_id(frame_id);
  out.poses().reserve(trajectory.size());
  for (const PoseStamped& pose : trajectory) {
    msg::PoseStamped p;
    p.stamp_ns(pose.stamp_ns);
    p.pose(to_msg(pose.T_frame_body));
    out.poses().push_back(p);
  }
  return out;
}

Trajectory from_msg(const msg::Trajectory& in) {
  Trajectory trajectory;
  trajectory.reserve(in.poses().size());
  for (const msg::PoseStamped& p : in.poses()) trajectory.push_back({p.stamp_ns(), from_msg(p.pose())});
  return trajectory;
}

msg::Odometry to_odometry_msg(const std::string& robot_id, std::int64_t stamp_ns, const std::string& frame_id,
                              const std::string& child_frame_id, const Eigen::Isometry3d& T_frame_child,
                              const Covariance6& covariance) {
  msg::Odometry out;
  out.robot_id(robot_id);
  out.header().stamp_ns(stamp_ns);
  out.header().frame_id(frame_id);
  out.child_frame_id(child_frame_id);
  out.pose(to_msg(T_frame_child));
  out.covariance(to_msg(covariance));
  return out;
}

void to_msg(const Keyframe& keyframe, const std::string& robot_id, msg::Keyframe& out) {
  out.robot_id(robot_id);
  out.header().stamp_ns(keyframe.stamp_ns);
  out.header().frame_id("odom");
  out.id(keyframe.id);
  out.pose(to_msg(keyframe.T_odom_sensor));
  out.covariance(to_msg(keyframe.covariance_from_previous));
  to_msg(keyframe.cloud, robot_id, out.cloud());
}

Keyframe from_msg(const msg::Keyframe& in) {
  Keyframe keyframe;
  keyframe.id = in.id();
  keyframe.stamp_ns = in.header().stamp_ns();
  keyframe.T_odom_sensor = from_msg(in.pose());
  keyframe.covariance_from_previous = from_msg(in.covariance());
  keyframe.cloud = from_msg(in.cloud());
  return keyframe;
}

void to_msg(const OccupancyGrid& grid, const std::string& robot_id, std::int64_t stamp_ns, msg::OccupancyGrid& out) {
  out.robot_id(robot_id);
  out.header().stamp_ns(stamp_ns);
  out.header().frame_id("map");
  out.resolution_m(grid.resolution_m);
  out.width(static_cast<std::uint32_t>(grid.width));
  out.height(static_cast<std::uint32_t>(grid.height));
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  origin.translation() = Eigen::Vector3d(grid.origin_x_m, grid.origin_y_m, 0.0);
  origin.linear() = Eigen::AngleAxisd(grid.origin_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.origin(to_msg(origin));
  std::vector<std::uint8_t>& cells = out.cells();
  cells.resize(grid.cells.size());
  for (std::size_t i = 0; i < grid.cells.size(); ++i) {
    cells[i] = grid.cells[i] == OccupancyGrid::kUnknown ? 255 : static_cast<std::uint8_t>(grid.cells[i]);
  }
}

OccupancyGrid from_msg(const msg::OccupancyGrid& in) {
  OccupancyGrid grid;
  grid.width = static_cast<int>(in.width());
  grid.height = static_cast<int>(in.height());
  grid.resolution_m = in.resolution_m();
  const Eigen::Isometry3d origin = from_msg(in.origin());
  grid.origin_x_m = origin.translation().x();
  grid.origin_y_m = origin.translation().y();
  const Eigen::Vector3d x_axis = origin.linear().col(0);
  grid.origin_yaw_rad = std::atan2(x_axis.y(), x_axis.x());
  grid.cells.resize(in.cells().size());
  for (std::size_t i = 0; i < in.cells().size(); ++i) {
    const std::uint8_t v = in.cells()[i];
    if (v != 255 && v > 100) {
      throw std::invalid_argument("occupancy grid from " + in.robot_id() + ": cell " + std::to_string(i) + " is " +
                                  std::to_string(v) + " (0..100, or 255 for unknown)");
    }
    grid.cells[i] = v == 255 ? OccupancyGrid::kUnknown : static_cast<std::int8_t>(v);
  }
  if (auto e = grid.Validate()) {
    throw std::invalid_argument("occupancy grid from " + in.robot_id() + ": " + e->field + " " + e->rule);
  }
  return grid;
}

void to_msg(const std::vector<PickSlot>& slots, const std::string& robot_id, std::int64_t stamp_ns, msg::PickSlots& out) {
  out.robot_id(robot_id);
  out.header().stamp_ns(stamp_ns);
  out.header().frame_id("map");
  out.slots().resize(slots.size());
  for (std::size_t i = 0; i < slots.size(); ++i) {
    const PickSlot& s = slots[i];
    msg::PickSlot& m = out.slots()[i];
    m.id(s.id);
    m.rack(s.rack);
    m.side(s.side);
    m.x(s.center_m.x());
    m.y(s.center_m.y());
    m.z(s.center_m.z());
    m.yaw(s.yaw_rad);
    m.along(s.along_m);
    m.depth(s.depth_m);
    m.in_production(s.in_production);
    m.score(s.score);
  }
}

std::vector<PickSlot> from_msg(const msg::PickSlots& in) {
  const std::string from = "pick-slots from " + in.robot_id();
  if (in.header().frame_id() != "map") {
    throw std::invalid_argument(from + ": frame '" + in.header().frame_id() + "' (expected map)");
  }
  std::vector<PickSlot> slots;
  slots.reserve(in.slots().size());
  std::set<std::string> ids;
  for (const msg::PickSlot& m : in.slots()) {
    PickSlot s;
    s.id = m.id();
    s.rack = m.rack();
    s.side = m.side();
    s.center_m = Eigen::Vector3d(m.x(), m.y(), m.z());
    s.yaw_rad = m.yaw();
    s.along_m = m.along();
    s.depth_m = m.depth();
    s.in_production = m.in_production();
    s.score = m.score();
    // The rules of the pick-slot JSON, so that what arrives can always be written.
    if (!s.center_m.allFinite() || !std::isfinite(s.yaw_rad) || !std::isfinite(s.score)) {
      throw std::invalid_argument(from + ": slot '" + s.id + "' has a non-finite number");
    }
    if (!(s.along_m > 0.0) || !(s.depth_m > 0.0)) {
      throw std::invalid_argument(from + ": slot '" + s.id + "' has an extent that is not > 0");
    }
    if (!ids.insert(s.id).second) throw std::invalid_argument(from + ": slot id '" + s.id + "' is there twice");
    slots.push_back(std::move(s));
  }
  return slots;
}

}  // namespace semmap::runtime
