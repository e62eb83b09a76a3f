#pragma once
// What a sample must satisfy before any component touches it. Any participant on the domain can
// write any topic, so every sample is checked on arrival (runtime::Reader does it): a robot id of
// the safe syntax, sizes within the resource limits and consistent with each other, finite
// numbers, unit quaternions, sane resolutions. A sample that fails is dropped, never handed on.
//
// Each check returns nullopt for a good sample, else the cause: a short, fixed phrase (the same
// for every sample with that defect, so that it is logged once) plus the offending value.

#include <optional>
#include <string>

#include <semmap/msg/DeclutteredGrid.h>
#include <semmap/msg/FlowMap.h>
#include <semmap/msg/Keyframe.h>
#include <semmap/msg/OccupancyGrid.h>
#include <semmap/msg/Odometry.h>
#include <semmap/msg/People.h>
#include <semmap/msg/PickSlots.h>
#include <semmap/msg/PlaceCategories.h>
#include <semmap/msg/PointCloud.h>
#include <semmap/msg/RobotClaim.h>
#include <semmap/msg/Status.h>
#include <semmap/msg/StorageRegions.h>
#include <semmap/msg/Trajectory.h>

#include "semmap/core/resource_limits.hpp"

namespace semmap::runtime {

// A defect of a sample: `cause` is the fixed phrase (the key for logging once), `detail` the value.
struct SampleDefect {
  std::string cause;
  std::string detail;
  std::string text() const { return detail.empty() ? cause : cause + " (" + detail + ")"; }
};
using SampleCheck = std::optional<SampleDefect>;

// Limits on the fields no resource limit covers.
inline constexpr double kMaxAbsCoordinate_m = 1e7;      // 10,000 km: beyond it a pose is garbage
inline constexpr double kMinGridResolution_m = 1e-3;    // 1 mm
inline constexpr double kMaxGridResolution_m = 100.0;   // 100 m
inline constexpr std::size_t kMaxNameLength = 256;      // frame ids, component names, slot ids
inline constexpr std::size_t kMaxStatusMessageLength = 4096;

SampleCheck check_sample(const msg::PointCloud& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::Trajectory& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::Keyframe& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::Odometry& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::PeopleDetections& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::OccupancyGrid& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::DeclutteredGrid& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::PickSlots& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::FlowMap& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::StorageRegions& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::PlaceCategories& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::Status& m, const ResourceLimits& limits);
SampleCheck check_sample(const msg::RobotClaim& m, const ResourceLimits& limits);

}  // namespace semmap::runtime
