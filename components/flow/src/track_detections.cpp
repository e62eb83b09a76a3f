#include "semmap/flow/track_detections.hpp"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace semmap::flow {

TrackedDetections track_detections(const std::vector<PersonDetection>& detections, const TrackerOptions& options) {
  // Refused with or without detections (the trackers below are made per robot).
  if (const auto e = options.Validate()) throw std::invalid_argument("TrackerOptions." + e->field + " " + e->rule);
  TrackedDetections out;
  std::map<std::string, std::vector<const PersonDetection*>> by_robot;  // robot_id order: reproducible ids
  for (const PersonDetection& d : detections) by_robot[d.robot_id].push_back(&d);
  out.robots = by_robot.size();
  std::int64_t robot_index = 0;
  for (auto& [robot, rows] : by_robot) {
    for (std::size_t i = 1; i < rows.size(); ++i) out.rows_reordered += rows[i]->stamp_s < rows[i - 1]->stamp_s;
    std::stable_sort(rows.begin(), rows.end(), [](const auto* a, const auto* b) { return a->stamp_s < b->stamp_s; });
    DetectionTracker tracker(options);
    const std::int64_t id_offset = robot_index++ * 1'000'000'000;
    for (std::size_t begin = 0; begin < rows.size();) {
      std::size_t end = begin;
      std::vector<Eigen::Vector2d> scan;
      while (end < rows.size() && rows[end]->stamp_s == rows[begin]->stamp_s) {
        scan.emplace_back(rows[end]->x_m, rows[end]->y_m);
        ++end;
      }
      for (PersonObservation o : tracker.update(rows[begin]->stamp_s, scan)) {
        o.person_id += id_offset;
        out.observations.push_back(o);
      }
      begin = end;
    }
    const TrackerStats& s = tracker.stats();
    out.stats.scans += s.scans;
    out.stats.scans_out_of_order += s.scans_out_of_order;
    out.stats.detections += s.detections;
    out.stats.detections_not_finite += s.detections_not_finite;
    out.stats.tracks_started += s.tracks_started;
    out.stats.observations += s.observations;
  }
  return out;
}

}  // namespace semmap::flow
