#pragma once
// Several robots' people detections (already in the fleet frame) as one time-ordered stream: the
// flow component's tracker takes one detection scan per stamp, in order, and drops a scan whose
// stamp is not newer than the last. Robots' streams run apart (simulated robots share one clock
// but are paced by their own odometry; real robots' messages arrive with their own latency), so
// a scan goes out once every robot heard from recently has sent one at least as new (a watermark
// merge): in stamp order, the robots' scans of one stamp as one, detections of one person by two
// robots (closer than merge_radius_m) as one, the more confident kept. A robot silent for
// silence_s (wall time) no longer holds the stream back.

#include <cstddef>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/options.hpp"

namespace semmap::fleet {

struct PeopleMergeOptions {
  double silence_s = 2.0;       // wall time after which a robot that sent nothing stops holding scans back
  double merge_radius_m = 0.3;  // two robots' detections this close in one scan are one person; 0: never merged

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

  // One robot's detections of one scan, arriving at wall time now_s. A scan not newer than one
  // already sent out is dropped (counted).
  void add(const std::string& robot_id, std::int64_t stamp_ns, const std::vector<PersonDetection2D>& detections,
           double now_s);
  // The scans every robot heard from within silence_s of now_s has caught up with, oldest first.
  std::vector<PeopleScan> take_ready(double now_s);
  // Every scan still waiting (on stop).
  std::vector<PeopleScan> flush();
  std::size_t dropped_late() const { return dropped_late_; }

 private:
  struct Stream {
    std::int64_t newest_ns = 0;
    double heard_s = 0.0;
  };
  PeopleScan merged(std::int64_t stamp_ns, std::vector<PersonDetection2D> detections) const;

  PeopleMergeOptions options_;
  std::map<std::string, Stream> streams_;
  std::map<std::int64_t, std::vector<PersonDetection2D>> waiting_;  // by stamp
  std::optional<std::int64_t> last_sent_ns_;
  std::size_t dropped_late_ = 0;
};

}  // namespace semmap::fleet
