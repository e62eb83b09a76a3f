#pragma once
// Several robots' people detections (already in the fleet frame) as one time-ordered stream: the
// flow component's tracker takes one detection scan per stamp, in order, and drops a scan whose
// stamp is not newer than the last (two simulated robots share one clock; real robots' messages
// interleave and arrive late). Messages wait until the newest stamp seen is reorder_window_s past
// them, then go out in stamp order, those with one stamp as one scan; detections of one person by
// two robots (closer than merge_radius_m in one scan) become one, the more confident kept.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"

namespace semmap::fleet {

struct PeopleMergeOptions {
  // How long (in stamps) a scan waits for other robots' of its time: simulated robots' clocks are
  // offset by their start skew (at 2x real time, 0.3 s let a fifth of one robot's scans come too late).
  double reorder_window_s = 1.0;
  double merge_radius_m = 0.3;    // two robots' detections this close in one scan are one person; 0: never merged

  std::optional<OptionError> Validate() const;
};

struct PersonDetection2D {
  Eigen::Vector2d position_m = Eigen::Vector2d::Zero();  // fleet frame
  double confidence = 0.0;
};

struct PeopleScan {
  std::int64_t stamp_ns = 0;
  std::vector<PersonDetection2D> detections;
};

class PeopleMerger {
 public:
  // Throws std::invalid_argument when options.Validate() fails.
  explicit PeopleMerger(const PeopleMergeOptions& options);

  // One robot's detections of one scan. A scan older than one already sent out is dropped (counted).
  void add(std::int64_t stamp_ns, const std::vector<PersonDetection2D>& detections);
  // The scans whose stamp is reorder_window_s or more before the newest stamp, oldest first.
  std::vector<PeopleScan> take_ready();
  // Every scan still waiting (on stop).
  std::vector<PeopleScan> flush();
  std::size_t dropped_late() const { return dropped_late_; }

 private:
  PeopleScan merged(std::int64_t stamp_ns, std::vector<PersonDetection2D> detections) const;

  PeopleMergeOptions options_;
  std::map<std::int64_t, std::vector<PersonDetection2D>> waiting_;  // by stamp
  std::optional<std::int64_t> newest_ns_;
  std::optional<std::int64_t> last_sent_ns_;
  std::size_t dropped_late_ = 0;
};

}  // namespace semmap::fleet
