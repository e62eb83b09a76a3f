#pragma once
// Every topic semmap uses, with the QoS profile it is published with. One topic carries all
// robots: robot_id is the key of every type. docs/architecture.md ("Topics and QoS") lists these with their types.

#include <optional>
#include <string>
#include <vector>

#include "semmap/core/fleet_robot_id.hpp"

namespace semmap::runtime {

// The fleet map's instance of every topic (docs/fleet.md).
using semmap::kFleetRobotId;

struct TopicSpec {
  std::string name;         // DDS topic name
  std::string qos_profile;  // data_writer / data_reader profile in config/dds/semmap_profiles.xml
};

namespace topics {
// Raw lidar scans in the sensor frame (semmap::msg::PointCloud).
inline const TopicSpec kScans{"semmap/scans", "stream"};
// Ground-truth trajectory of a recording or simulation (semmap::msg::Trajectory), map-like.
inline const TopicSpec kGroundTruth{"semmap/ground_truth", "map"};
// Keyframes of the lidar odometry (semmap::msg::Keyframe).
inline const TopicSpec kKeyframes{"semmap/keyframes", "lossless"};
// Odometry at scan rate (semmap::msg::Odometry): wheel odometry from a robot or the simulator.
inline const TopicSpec kWheelOdometry{"semmap/wheel_odometry", "stream"};
// Lidar odometry at scan rate (semmap::msg::Odometry, frame "odom": the first scan's pose).
inline const TopicSpec kLidarOdometry{"semmap/odometry", "stream"};
// Optimised keyframe poses of the pose graph, T_map_sensor (semmap::msg::Trajectory), map-like:
// a late joiner gets the latest.
inline const TopicSpec kPoses{"semmap/poses", "map"};
// The assembled, voxel-filtered 3D map (semmap::msg::PointCloud, frame "map"), map-like.
inline const TopicSpec kMapCloud{"semmap/map_cloud", "map"};
// The 2D navigation map of the occupancy component (semmap::msg::OccupancyGrid), map-like.
inline const TopicSpec kOccupancy{"semmap/occupancy", "map"};
// Racks and pick-slots of the shelves component (semmap::msg::PickSlots), map-like.
inline const TopicSpec kPickSlots{"semmap/pick_slots", "map"};
// The occupancy map after ROSE decluttering (semmap::msg::DeclutteredGrid), map-like.
inline const TopicSpec kDecluttered{"semmap/decluttered", "map"};
// People detected by a robot's detector (semmap::msg::PeopleDetections).
inline const TopicSpec kPeople{"semmap/people", "stream"};
// The flow component's CLiFF-map of people's motion (semmap::msg::FlowMap), map-like.
inline const TopicSpec kFlow{"semmap/flow", "map"};
// Suggested temporary pallet storage of the storage component (semmap::msg::StorageRegions),
// map-like.
inline const TopicSpec kStorage{"semmap/storage", "map"};
// Unsupervised place categories of the places component (semmap::msg::PlaceCategories), map-like.
inline const TopicSpec kPlaces{"semmap/places", "map"};
// Component heartbeats (semmap::msg::Status), keyed by robot and component.
inline const TopicSpec kStatus{"semmap/status", "map"};
}  // namespace topics

// The IDL type a topic carries.
enum class MessageKind {
  kPointCloud,
  kTrajectory,
  kKeyframe,
  kStatus,
  kOdometry,
  kPeople,
  kOccupancyGrid,
  kPickSlots,
  kDeclutteredGrid,
  kFlowMap,
  kStorageRegions,
  kPlaceCategories
};

struct KnownTopic {
  TopicSpec spec;
  MessageKind kind;
};

// Every topic above with its type, for tools that work on topics by name (recorder, docs).
inline std::vector<KnownTopic> known_topics() {
  return {{topics::kScans, MessageKind::kPointCloud},
          {topics::kGroundTruth, MessageKind::kTrajectory},
          {topics::kKeyframes, MessageKind::kKeyframe},
          {topics::kStatus, MessageKind::kStatus},
          {topics::kWheelOdometry, MessageKind::kOdometry},
          {topics::kPeople, MessageKind::kPeople},
          {topics::kLidarOdometry, MessageKind::kOdometry},
          {topics::kPoses, MessageKind::kTrajectory},
          {topics::kMapCloud, MessageKind::kPointCloud},
          {topics::kOccupancy, MessageKind::kOccupancyGrid},
          {topics::kPickSlots, MessageKind::kPickSlots},
          {topics::kDecluttered, MessageKind::kDeclutteredGrid},
          {topics::kFlow, MessageKind::kFlowMap},
          {topics::kStorage, MessageKind::kStorageRegions},
          {topics::kPlaces, MessageKind::kPlaceCategories}};
}

inline std::optional<KnownTopic> find_known_topic(const std::string& name) {
  for (const KnownTopic& topic : known_topics()) {
    if (topic.spec.name == name) return topic;
  }
  return std::nullopt;
}

}  // namespace semmap::runtime
