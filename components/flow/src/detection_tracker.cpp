#include "semmap/flow/detection_tracker.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace semmap::flow {

std::optional<OptionError> TrackerOptions::Validate() const {
  if (auto e = require_positive("gate_m", gate_m)) return e;
  if (auto e = require_positive("max_coast_s", max_coast_s)) return e;
  if (auto e = require_positive("velocity_window_s", velocity_window_s)) return e;
  if (auto e = require_in_range("min_hits", min_hits, 2, 1000)) return e;
  if (auto e = require_non_negative("min_span_s", min_span_s)) return e;
  if (min_span_s > velocity_window_s) {
    return OptionError{"min_span_s", "must be <= velocity_window_s (the window never spans more)"};
  }
  return std::nullopt;
}

DetectionTracker::DetectionTracker(const TrackerOptions& options) : options_(options) {
  if (const auto e = options_.Validate()) throw std::invalid_argument("TrackerOptions." + e->field + " " + e->rule);
}

void DetectionTracker::refit(Track& track) const {
  const auto& w = track.window;
  if (w.size() < 2) {
    track.velocity_mps.setZero();
    return;
  }
  double mean_t = 0.0;
  Eigen::Vector2d mean_p = Eigen::Vector2d::Zero();
  for (const auto& [t, p] : w) {
    mean_t += t;
    mean_p += p;
  }
  mean_t /= static_cast<double>(w.size());
  mean_p /= static_cast<double>(w.size());
  double stt = 0.0;
  Eigen::Vector2d stp = Eigen::Vector2d::Zero();
  for (const auto& [t, p] : w) {
    stt += (t - mean_t) * (t - mean_t);
    stp += (t - mean_t) * (p - mean_p);
  }
  track.velocity_mps = stt > 0.0 ? Eigen::Vector2d(stp / stt) : Eigen::Vector2d::Zero();
}

std::vector<PersonObservation> DetectionTracker::update(double stamp_s, const std::vector<Eigen::Vector2d>& detections_m) {
  std::vector<PersonObservation> out;
  ++stats_.scans;
  if (!std::isfinite(stamp_s) || (last_stamp_s_ && stamp_s <= *last_stamp_s_)) {
    ++stats_.scans_out_of_order;
    return out;
  }
  last_stamp_s_ = stamp_s;
  tracks_.erase(std::remove_if(tracks_.begin(), tracks_.end(),
                               [&](const Track& t) { return stamp_s - t.last_seen_s > options_.max_coast_s; }),
                tracks_.end());
  std::vector<std::size_t> valid;
  for (std::size_t d = 0; d < detections_m.size(); ++d) {
    ++stats_.detections;
    if (detections_m[d].allFinite()) {
      valid.push_back(d);
    } else {
      ++stats_.detections_not_finite;
    }
  }
  // Greedy nearest neighbour: the closest (track, detection) pairs inside the gate first.
  std::vector<std::tuple<double, std::size_t, std::size_t>> pairs;
  for (std::size_t t = 0; t < tracks_.size(); ++t) {
    const Track& track = tracks_[t];
    const Eigen::Vector2d predicted = track.window.back().second + track.velocity_mps * (stamp_s - track.window.back().first);
    for (std::size_t d : valid) {
      const double dist = (detections_m[d] - predicted).norm();
      if (dist <= options_.gate_m) pairs.emplace_back(dist, t, d);
    }
  }
  std::sort(pairs.begin(), pairs.end());
  std::vector<bool> track_taken(tracks_.size(), false), detection_taken(detections_m.size(), false);
  for (const auto& [dist, t, d] : pairs) {
    if (track_taken[t] || detection_taken[d]) continue;
    track_taken[t] = detection_taken[d] = true;
    Track& track = tracks_[t];
    track.window.emplace_back(stamp_s, detections_m[d]);
    while (track.window.front().first < stamp_s - options_.velocity_window_s) track.window.pop_front();
    ++track.hits;
    track.last_seen_s = stamp_s;
    refit(track);
    const double span = track.window.back().first - track.window.front().first;
    if (track.hits >= options_.min_hits && span >= options_.min_span_s) {
      PersonObservation o;
      o.stamp_s = stamp_s;
      o.person_id = track.id;
      o.x_m = detections_m[d].x();
      o.y_m = detections_m[d].y();
      o.speed_mps = track.velocity_mps.norm();
      o.heading_rad = o.speed_mps > 0.0 ? std::atan2(track.velocity_mps.y(), track.velocity_mps.x()) : 0.0;
      out.push_back(o);
    }
  }
  for (std::size_t d : valid) {
    if (detection_taken[d]) continue;
    Track track;
    track.id = next_id_++;
    track.window.emplace_back(stamp_s, detections_m[d]);
    track.hits = 1;
    track.last_seen_s = stamp_s;
    tracks_.push_back(std::move(track));
    ++stats_.tracks_started;
  }
  stats_.observations += out.size();
  return out;
}

}  // namespace semmap::flow
