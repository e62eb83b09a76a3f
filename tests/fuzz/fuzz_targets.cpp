#include "fuzz_targets.hpp"

#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <stdexcept>
#include <string_view>

#include <semmap/msg/DeclutteredGridPubSubTypes.h>
#include <semmap/msg/FlowMapPubSubTypes.h>
#include <semmap/msg/KeyframePubSubTypes.h>
#include <semmap/msg/OccupancyGridPubSubTypes.h>
#include <semmap/msg/OdometryPubSubTypes.h>
#include <semmap/msg/PeoplePubSubTypes.h>
#include <semmap/msg/PickSlotsPubSubTypes.h>
#include <semmap/msg/PlaceCategoriesPubSubTypes.h>
#include <semmap/msg/PointCloudPubSubTypes.h>
#include <semmap/msg/RobotClaimPubSubTypes.h>
#include <semmap/msg/StatusPubSubTypes.h>
#include <semmap/msg/StorageRegionsPubSubTypes.h>
#include <semmap/msg/TrajectoryPubSubTypes.h>

#include "semmap/core/carmen.hpp"
#include "semmap/core/config.hpp"
#include "semmap/core/g2o.hpp"
#include "semmap/core/io_error.hpp"
#include "semmap/core/kitti.hpp"
#include "semmap/core/map_server.hpp"
#include "semmap/core/pcd.hpp"
#include "semmap/core/people_tracks.hpp"
#include "semmap/core/pick_slots.hpp"
#include "semmap/core/ply.hpp"
#include "semmap/core/tum.hpp"
#include "semmap/flow/cliff_map.hpp"
#include "semmap/runtime/checked_type.hpp"
#include "semmap/runtime/convert.hpp"
#include "semmap/runtime/sample_checks.hpp"

namespace semmap::fuzz {
namespace {

// Small limits: a fuzzer input is at most a few KiB, and the limits are what bounds memory.
ResourceLimits fuzz_limits() {
  ResourceLimits limits;
  limits.max_file_bytes = 1 << 20;
  limits.max_decompressed_bytes = 16 << 20;
  limits.max_grid_cells = 1 << 20;
  limits.max_cloud_points = 1 << 18;
  limits.max_elements = 1 << 18;
  return limits;
}

std::string text_of(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

// Readers that take only a path get the bytes through a file of this process.
std::string write_temp(const std::uint8_t* data, std::size_t size, const char* extension) {
  const std::string path = "/tmp/semmap_fuzz_" + std::to_string(::getpid()) + extension;
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  return path;
}

// The documented outcome of a reader: a result or a ParseError; anything else escapes and is a
// finding (libFuzzer reports the uncaught exception as a crash).
template <class Read>
void expect_parse(Read&& read) {
  try {
    read();
  } catch (const ParseError&) {
  }
}

void fuzz_pcd(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_pcd(std::string_view(reinterpret_cast<const char*>(d), n), "f.pcd", fuzz_limits()); });
}
void fuzz_ply(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_ply(std::string_view(reinterpret_cast<const char*>(d), n), "f.ply", fuzz_limits()); });
}
void fuzz_tum(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_tum(text_of(d, n), "f.tum", fuzz_limits()); });
}
void fuzz_g2o(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_g2o(text_of(d, n), "f.g2o", fuzz_limits()); });
}
void fuzz_carmen(const std::uint8_t* d, std::size_t n) {
  // Through the file reader: it recognises gzip by its magic bytes and inflates with a bound.
  const std::string path = write_temp(d, n, ".log");
  expect_parse([&] { read_carmen(path, fuzz_limits()); });
}
void fuzz_thor_csv(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_thor_csv(text_of(d, n), "f.csv", fuzz_limits()); });
}
void fuzz_eth_obsmat(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_eth_obsmat(text_of(d, n), "obsmat.txt", kEthSeqEthVideoFps, fuzz_limits()); });
}
void fuzz_pick_slots(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_pick_slots(text_of(d, n), "slots.json", fuzz_limits()); });
}
void fuzz_map_yaml(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_map_metadata(text_of(d, n), "/nonexistent/map.yaml"); });
}
void fuzz_pgm(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { parse_pgm(std::string_view(reinterpret_cast<const char*>(d), n), "f.pgm", fuzz_limits()); });
}
void fuzz_kitti_bin(const std::uint8_t* d, std::size_t n) {
  const std::string path = write_temp(d, n, ".bin");
  expect_parse([&] { read_kitti_bin(path, fuzz_limits()); });
}
void fuzz_cliff_csv(const std::uint8_t* d, std::size_t n) {
  expect_parse([&] { flow::parse_cliff_csv(text_of(d, n), "cliff.csv"); });
}
void fuzz_config_yaml(const std::uint8_t* d, std::size_t n) {
  // The strict config layer every launch config, site and world goes through.
  try {
    const config::Node root = config::Node::from_string(text_of(d, n), "f.yaml");
    root.optional<double>("rate_hz", 1.0);
    root.optional_children("robots");
    root.check_all_keys_used();
  } catch (const config::ConfigError&) {
  }
}

// A serialized sample as Fast DDS hands it to a reader: deserialize (false: dropped by Fast DDS),
// check (a defect: dropped by the reader), and convert as the nodes do (std::invalid_argument is
// the converters' documented refusal).
template <class PubSubType, class Convert>
void fuzz_sample(const std::uint8_t* d, std::size_t n, Convert&& convert) {
  runtime::CheckedType<PubSubType> type;  // what every semmap reader registers
  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(n));
  std::copy(d, d + n, payload.data);
  payload.length = static_cast<std::uint32_t>(n);
  typename PubSubType::type message;
  if (!type.deserialize(&payload, &message)) return;
  if (runtime::check_sample(message, fuzz_limits())) return;
  try {
    convert(message);
  } catch (const std::invalid_argument&) {
  }
}

template <class PubSubType>
void fuzz_sample_checked(const std::uint8_t* d, std::size_t n) {
  fuzz_sample<PubSubType>(d, n, [](const typename PubSubType::type&) {});
}

void fuzz_dds_point_cloud(const std::uint8_t* d, std::size_t n) {
  fuzz_sample<msg::PointCloudPubSubType>(d, n, [](const msg::PointCloud& m) { runtime::from_msg(m); });
}
void fuzz_dds_keyframe(const std::uint8_t* d, std::size_t n) {
  fuzz_sample<msg::KeyframePubSubType>(d, n, [](const msg::Keyframe& m) { runtime::from_msg(m); });
}
void fuzz_dds_trajectory(const std::uint8_t* d, std::size_t n) {
  fuzz_sample<msg::TrajectoryPubSubType>(d, n, [](const msg::Trajectory& m) { runtime::from_msg(m); });
}
void fuzz_dds_occupancy_grid(const std::uint8_t* d, std::size_t n) {
  fuzz_sample<msg::OccupancyGridPubSubType>(d, n, [](const msg::OccupancyGrid& m) { runtime::from_msg(m); });
}
void fuzz_dds_pick_slots(const std::uint8_t* d, std::size_t n) {
  fuzz_sample<msg::PickSlotsPubSubType>(d, n, [](const msg::PickSlots& m) { runtime::from_msg(m); });
}
void fuzz_dds_odometry(const std::uint8_t* d, std::size_t n) {
  fuzz_sample<msg::OdometryPubSubType>(d, n, [](const msg::Odometry& m) { runtime::from_msg(m.pose()); });
}

}  // namespace

const std::vector<NamedTarget>& targets() {
  static const std::vector<NamedTarget> all = {
      {"pcd", fuzz_pcd},
      {"ply", fuzz_ply},
      {"tum", fuzz_tum},
      {"g2o", fuzz_g2o},
      {"carmen", fuzz_carmen},
      {"thor_csv", fuzz_thor_csv},
      {"eth_obsmat", fuzz_eth_obsmat},
      {"pick_slots", fuzz_pick_slots},
      {"map_yaml", fuzz_map_yaml},
      {"pgm", fuzz_pgm},
      {"kitti_bin", fuzz_kitti_bin},
      {"cliff_csv", fuzz_cliff_csv},
      {"config_yaml", fuzz_config_yaml},
      {"dds_point_cloud", fuzz_dds_point_cloud},
      {"dds_keyframe", fuzz_dds_keyframe},
      {"dds_trajectory", fuzz_dds_trajectory},
      {"dds_odometry", fuzz_dds_odometry},
      {"dds_occupancy_grid", fuzz_dds_occupancy_grid},
      {"dds_pick_slots", fuzz_dds_pick_slots},
      {"dds_people", fuzz_sample_checked<msg::PeopleDetectionsPubSubType>},
      {"dds_decluttered_grid", fuzz_sample_checked<msg::DeclutteredGridPubSubType>},
      {"dds_flow_map", fuzz_sample_checked<msg::FlowMapPubSubType>},
      {"dds_storage_regions", fuzz_sample_checked<msg::StorageRegionsPubSubType>},
      {"dds_place_categories", fuzz_sample_checked<msg::PlaceCategoriesPubSubType>},
      {"dds_status", fuzz_sample_checked<msg::StatusPubSubType>},
      {"dds_robot_claim", fuzz_sample_checked<msg::RobotClaimPubSubType>},
  };
  return all;
}

}  // namespace semmap::fuzz
