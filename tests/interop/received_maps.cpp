#include "received_maps.hpp"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "semmap/core/checksum.hpp"

namespace semmap::interop {
namespace {

// Yaw of a rotation about z given as a unit quaternion (x, y, z, w).
double yaw_of(const semmap_msg_Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

std::string text(const char* s) { return s == nullptr ? std::string() : std::string(s); }

std::uint32_t crc_of(const dds_sequence_octet& bytes) { return crc32(bytes._buffer, bytes._length); }

// Cells in percent 0..100 or 255 (unknown), as the IDL defines them, into semmap's int8 cells.
OccupancyGrid grid_from(const char* robot_id, std::uint32_t width, std::uint32_t height, double resolution_m,
                        const semmap_msg_Pose3& origin, const dds_sequence_octet& cells) {
  const std::string robot = text(robot_id);
  OccupancyGrid grid;
  grid.width = static_cast<int>(width);
  grid.height = static_cast<int>(height);
  grid.resolution_m = resolution_m;
  grid.origin_x_m = origin.position.x;
  grid.origin_y_m = origin.position.y;
  grid.origin_yaw_rad = yaw_of(origin.orientation);
  grid.cells.resize(cells._length);
  for (std::uint32_t i = 0; i < cells._length; ++i) {
    const std::uint8_t v = cells._buffer[i];
    if (v != 255 && v > 100) {
      throw std::invalid_argument("grid from " + robot + ": cell " + std::to_string(i) + " is " + std::to_string(v) +
                                  " (0..100, or 255 for unknown)");
    }
    grid.cells[i] = v == 255 ? OccupancyGrid::kUnknown : static_cast<std::int8_t>(v);
  }
  if (auto e = grid.Validate()) throw std::invalid_argument("grid from " + robot + ": " + e->field + " " + e->rule);
  return grid;
}

nlohmann::json header_of(const char* robot_id, const semmap_msg_MessageHeader& header, std::uint64_t version) {
  return {{"robot_id", text(robot_id)},
          {"stamp_ns", header.stamp_ns},
          {"frame_id", text(header.frame_id)},
          {"version", version}};
}

nlohmann::json grid_summary(nlohmann::json j, std::uint32_t width, std::uint32_t height, double resolution_m,
                            const dds_sequence_octet& cells) {
  std::size_t occupied = 0, free = 0, unknown = 0;
  for (std::uint32_t i = 0; i < cells._length; ++i) {
    const std::uint8_t v = cells._buffer[i];
    unknown += v == 255;
    free += v == 0;
    occupied += v == 100;
  }
  j["width"] = width;
  j["height"] = height;
  j["resolution_m"] = resolution_m;
  j["cells"] = cells._length;
  j["cells_crc32"] = crc_of(cells);
  j["cells_unknown"] = unknown;
  j["cells_free"] = free;        // exactly 0 %
  j["cells_occupied"] = occupied;  // exactly 100 %
  return j;
}

}  // namespace

OccupancyGrid to_grid(const semmap_msg_OccupancyGrid& msg) {
  return grid_from(msg.robot_id, msg.width, msg.height, msg.resolution_m, msg.origin, msg.cells);
}

OccupancyGrid to_grid(const semmap_msg_DeclutteredGrid& msg) {
  return grid_from(msg.robot_id, msg.width, msg.height, msg.resolution_m, msg.origin, msg.cells);
}

std::vector<PickSlot> to_pick_slots(const semmap_msg_PickSlots& msg) {
  std::vector<PickSlot> slots;
  slots.reserve(msg.slots._length);
  for (std::uint32_t i = 0; i < msg.slots._length; ++i) {
    const semmap_msg_PickSlot& m = msg.slots._buffer[i];
    PickSlot s;
    s.id = text(m.id);
    s.rack = text(m.rack);
    s.side = text(m.side);
    s.center_m = Eigen::Vector3d(m.x, m.y, m.z);
    s.yaw_rad = m.yaw;
    s.along_m = m.along;
    s.depth_m = m.depth;
    s.in_production = m.in_production;
    s.score = m.score;
    slots.push_back(std::move(s));
  }
  return slots;
}

nlohmann::json summary(const semmap_msg_OccupancyGrid& msg) {
  nlohmann::json j = grid_summary(header_of(msg.robot_id, msg.header, msg.version), msg.width, msg.height,
                                  msg.resolution_m, msg.cells);
  j["keyframes"] = msg.keyframes;
  j["h_min_m"] = msg.h_min_m;
  j["h_max_m"] = msg.h_max_m;
  return j;
}

nlohmann::json summary(const semmap_msg_DeclutteredGrid& msg) {
  nlohmann::json j = grid_summary(header_of(msg.robot_id, msg.header, msg.version), msg.width, msg.height,
                                  msg.resolution_m, msg.cells);
  j["input_version"] = msg.input_version;
  j["directions"] = msg.directions_rad._length;
  j["occupied_cells"] = msg.occupied_cells;
  j["removed_cells"] = msg.removed_cells;
  return j;
}

nlohmann::json summary(const semmap_msg_PickSlots& msg) {
  nlohmann::json j = header_of(msg.robot_id, msg.header, msg.version);
  j["site"] = text(msg.site);
  j["slots"] = msg.slots._length;
  j["racks"] = msg.racks._length;
  return j;
}

nlohmann::json summary(const semmap_msg_StorageRegions& msg) {
  nlohmann::json j = header_of(msg.robot_id, msg.header, msg.version);
  j["regions"] = msg.regions._length;
  j["storage_area_m2"] = msg.storage_area_m2;
  j["used_flow"] = msg.used_flow;
  j["width"] = msg.width;
  j["height"] = msg.height;
  j["mask_crc32"] = crc_of(msg.mask);
  return j;
}

nlohmann::json summary(const semmap_msg_FlowMap& msg) {
  nlohmann::json j = header_of(msg.robot_id, msg.header, msg.version);
  j["locations"] = msg.locations._length;
  j["observations"] = msg.observations;
  return j;
}

nlohmann::json summary(const semmap_msg_PlaceCategories& msg) {
  nlohmann::json j = header_of(msg.robot_id, msg.header, msg.version);
  j["category_count"] = msg.category_count;
  j["scans"] = msg.scans._length;
  return j;
}

}  // namespace semmap::interop
