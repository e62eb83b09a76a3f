#pragma once
// Detections without identities (one scan's people positions in the map frame) into short tracks,
// so that each detection gets a speed and a heading: nearest-neighbour association inside a gate
// around each track's predicted position, velocity by a least-squares line through the track's
// last velocity_window_s of positions (consecutive 10 Hz positions with 10 cm noise differ by
// 1.4 m/s of noise; a 1 s line brings that to ~0.1 m/s).

#include <Eigen/Core>
#include <cstdint>
#include <deque>
#include <optional>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/core/people_tracks.hpp"

namespace semmap::flow {

struct TrackerOptions {
  double gate_m = 1.0;              // a detection joins a track predicted within this (a walker moves 0.15 m per 10 Hz scan)
  double max_coast_s = 0.5;         // a track unseen this long ends (5 missed scans at 10 Hz)
  double velocity_window_s = 1.0;   // positions the velocity line is fitted through
  int min_hits = 5;                 // a track gives observations from its min_hits-th detection on (clutter rarely lasts)
  double min_span_s = 0.3;          // ... and once its window spans this much time

  std::optional<OptionError> Validate() const;
};

struct TrackerStats {
  std::size_t scans = 0;
  std::size_t scans_out_of_order = 0;  // stamp not after the previous scan's: ignored
  std::size_t detections = 0;
  std::size_t detections_not_finite = 0;  // ignored
  std::size_t tracks_started = 0;
  std::size_t observations = 0;        // emitted
};

class DetectionTracker {
 public:
  // Throws std::invalid_argument naming the field when options.Validate() fails.
  explicit DetectionTracker(const TrackerOptions& options = {});

  // One scan's detections at stamp_s. Returns an observation (person_id = track id) for every
  // detection that joined a track old enough to have a velocity. A scan whose stamp is not after
  // the previous one's is ignored (counted in stats()).
  std::vector<PersonObservation> update(double stamp_s, const std::vector<Eigen::Vector2d>& detections_m);

  std::size_t live_tracks() const { return tracks_.size(); }
  const TrackerStats& stats() const { return stats_; }

 private:
  struct Track {
    std::int64_t id = 0;
    std::deque<std::pair<double, Eigen::Vector2d>> window;  // (stamp s, position m)
    Eigen::Vector2d velocity_mps = Eigen::Vector2d::Zero();
    int hits = 0;
    double last_seen_s = 0.0;
  };
  void refit(Track& track) const;

  TrackerOptions options_;
  std::vector<Track> tracks_;
  std::int64_t next_id_ = 1;
  std::optional<double> last_stamp_s_;
  TrackerStats stats_;
};

}  // namespace semmap::flow
