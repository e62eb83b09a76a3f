#include "storage_convert.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "semmap/runtime/convert.hpp"

namespace semmap::storage {
namespace {

msg::Point2 to_point(const Eigen::Vector2d& p) {
  msg::Point2 m;
  m.x(p.x());
  m.y(p.y());
  return m;
}

Eigen::Vector2d from_point(const msg::Point2& m) { return {m.x(), m.y()}; }

}  // namespace

void to_msg(const StorageResult& r, msg::StorageRegions& out) {
  out.used_flow(r.used_flow);
  out.busy_intensity_threshold(r.busy_intensity_threshold);
  out.traversable_area_m2(r.traversable_area_m2);
  out.busy_area_m2(r.busy_area_m2);
  out.storage_area_m2(r.storage_area_m2);
  out.regions().resize(r.regions.size());
  for (std::size_t i = 0; i < r.regions.size(); ++i) {
    const StorageRegion& region = r.regions[i];
    msg::StorageRegion& m = out.regions()[i];
    m.id(static_cast<std::uint32_t>(region.id));
    m.area_m2(region.area_m2);
    m.centroid(to_point(region.centroid_m));
    m.polygon().clear();
    for (const Eigen::Vector2d& p : region.polygon_m) m.polygon().push_back(to_point(p));
  }
  out.busy_locations().clear();
  for (const Eigen::Vector2d& p : r.busy_locations_m) out.busy_locations().push_back(to_point(p));
  out.resolution_m(r.grid.resolution_m);
  out.width(static_cast<std::uint32_t>(r.grid.width));
  out.height(static_cast<std::uint32_t>(r.grid.height));
  Eigen::Isometry3d origin = Eigen::Isometry3d::Identity();
  origin.translation() = Eigen::Vector3d(r.grid.origin_x_m, r.grid.origin_y_m, 0.0);
  origin.linear() = Eigen::AngleAxisd(r.grid.origin_yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  out.origin(runtime::to_msg(origin));
  out.mask(r.storage);
}

StorageResult from_msg(const msg::StorageRegions& in) {
  const std::size_t cells = static_cast<std::size_t>(in.width()) * in.height();
  if (in.mask().size() != cells) {
    throw std::invalid_argument("storage regions of " + in.robot_id() + ": mask of " +
                                std::to_string(in.mask().size()) + " cells for a " + std::to_string(in.width()) +
                                " x " + std::to_string(in.height()) + " map");
  }
  if (!std::isfinite(in.resolution_m()) || in.resolution_m() <= 0.0) {
    throw std::invalid_argument("storage regions of " + in.robot_id() + ": resolution " +
                                std::to_string(in.resolution_m()) + " m (must be finite and > 0)");
  }
  const Eigen::Isometry3d origin = runtime::from_msg(in.origin());
  if (!origin.matrix().allFinite()) {
    throw std::invalid_argument("storage regions of " + in.robot_id() + ": the map origin is not finite");
  }
  StorageResult r;
  r.used_flow = in.used_flow();
  r.busy_intensity_threshold = in.busy_intensity_threshold();
  r.traversable_area_m2 = in.traversable_area_m2();
  r.busy_area_m2 = in.busy_area_m2();
  r.storage_area_m2 = in.storage_area_m2();
  for (const msg::StorageRegion& m : in.regions()) {
    StorageRegion region;
    region.id = static_cast<int>(m.id());
    region.area_m2 = m.area_m2();
    region.centroid_m = from_point(m.centroid());
    for (const msg::Point2& p : m.polygon()) region.polygon_m.push_back(from_point(p));
    r.regions.push_back(std::move(region));
  }
  for (const msg::Point2& p : in.busy_locations()) r.busy_locations_m.push_back(from_point(p));
  r.grid.resolution_m = in.resolution_m();
  r.grid.width = static_cast<int>(in.width());
  r.grid.height = static_cast<int>(in.height());
  r.grid.origin_x_m = origin.translation().x();
  r.grid.origin_y_m = origin.translation().y();
  r.grid.origin_yaw_rad = std::atan2(origin.linear()(1, 0), origin.linear()(0, 0));
  r.storage = in.mask();
  r.busy.assign(cells, 0);  // not carried: the busy locations are
  return r;
}

}  // namespace semmap::storage
