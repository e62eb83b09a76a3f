#pragma once
// Offline tracking of a detector's output (semmap flow on a detections CSV): the detections of each
// robot, scan by scan in stamp order, through its own DetectionTracker, as the flow component does
// live. Track ids are made unique across robots (robot k's tracks from k * 10^9 on).

#include <string>
#include <vector>

#include "semmap/core/people_detections.hpp"
#include "semmap/core/people_tracks.hpp"
#include "semmap/flow/detection_tracker.hpp"

namespace semmap::flow {

struct TrackedDetections {
  std::vector<PersonObservation> observations;  // with speed and heading, in stamp order per robot
  TrackerStats stats;                           // summed over the robots
  std::size_t robots = 0;
  std::size_t rows_reordered = 0;  // rows whose stamp went back within their robot: sorted (stably), not dropped
};

// Throws std::invalid_argument naming the field when options.Validate() fails.
TrackedDetections track_detections(const std::vector<PersonDetection>& detections, const TrackerOptions& options = {});

}  // namespace semmap::flow
