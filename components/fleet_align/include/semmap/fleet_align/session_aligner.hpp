#pragma once
// A robot session whose map frame is unknown (a robot without a configured frame, or a robot
// whose pipeline restarted) aligned to the fleet map as it is: the fleet's keyframes, in the fleet
// frame, are the reference robot of a FleetAligner, so the T_a_b it finds is T_fleet_sessionmap.
// Called again as the session grows; descriptors are kept by fleet keyframe id, so each keyframe's
// NDT histogram is computed once.

#include <cstdint>
#include <functional>
#include <optional>
#include <unordered_map>
#include <vector>

#include "semmap/core/keyframe.hpp"
#include "semmap/fleet_align/fleet_aligner.hpp"

namespace semmap::fleet_align {

class SessionAligner {
 public:
  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit SessionAligner(const FleetAlignOptions& options);

  // fleet_keyframes: T_odom_sensor in the fleet frame; session_keyframes: in the session's own map
  // frame; both by stamp, with fleet-unique ids. The reference's chain edges join keyframes of
  // different robots: they hold the fleet map as it is while the session's frame is fitted.
  // prior_T_fleet_session: where the session is expected (a restarted robot: its last pose before
  // the restart, as a robot stops when its pipeline dies); looked for there first, then anywhere
  // by descriptor, and the reason names both tries when neither aligns.
  AlignmentOutcome align(const std::vector<Keyframe>& fleet_keyframes, const std::vector<Keyframe>& session_keyframes,
                         const std::optional<Eigen::Isometry3d>& prior_T_fleet_session = std::nullopt,
                         const std::function<bool()>& cancelled = {});

  // Descriptors kept (one per fleet keyframe id seen).
  std::size_t cached_descriptors() const { return descriptors_.size(); }

 private:
  const places::NdtHistogram& descriptor(const Keyframe& keyframe);

  FleetAlignOptions options_;
  struct Cached {
    std::size_t points = 0;  // of the cloud it was computed from
    places::NdtHistogram descriptor;
  };
  std::unordered_map<std::uint64_t, Cached> descriptors_;
};

}  // namespace semmap::fleet_align
