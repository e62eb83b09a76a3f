#include "semmap/fleet/people_merger.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semmap::fleet {

std::optional<OptionError> PeopleMergeOptions::Validate() const {
  if (auto e = require_non_negative("silence_s", silence_s)) return e;
  if (auto e = require_non_negative("merge_radius_m", merge_radius_m)) return e;
  if (!std::isfinite(silence_s)) return OptionError{"silence_s", "must be finite"};
  if (!std::isfinite(merge_radius_m)) return OptionError{"merge_radius_m", "must be finite"};
  return std::nullopt;
}

PeopleMerger::PeopleMerger(const PeopleMergeOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("people merge: " + e->field + ": " + e->rule);
}

void PeopleMerger::add(const std::string& robot_id, std::int64_t stamp_ns,
                       const std::vector<PersonDetection2D>& detections, double now_s) {
  Stream& stream = streams_[robot_id];
  stream.newest_ns = std::max(stream.newest_ns, stamp_ns);
  stream.heard_s = now_s;
  if (last_sent_ns_ && stamp_ns <= *last_sent_ns_) {
    ++dropped_late_;
    return;
  }
  std::vector<PersonDetection2D>& scan = waiting_[stamp_ns];
  scan.insert(scan.end(), detections.begin(), detections.end());
}

std::vector<PeopleScan> PeopleMerger::take_ready(double now_s) {
  std::vector<PeopleScan> ready;
  // The watermark: the oldest of the newest stamps of the robots heard from recently.
  std::optional<std::int64_t> watermark;
  for (const auto& [robot, stream] : streams_) {
    if (now_s - stream.heard_s > options_.silence_s) continue;
    watermark = std::min(watermark.value_or(stream.newest_ns), stream.newest_ns);
  }
  if (!watermark) return flush();  // everyone fell silent: nothing more is coming for now
  while (!waiting_.empty() && waiting_.begin()->first <= *watermark) {
    auto node = waiting_.extract(waiting_.begin());
    last_sent_ns_ = node.key();
    ready.push_back(merged(node.key(), std::move(node.mapped())));
  }
  return ready;
}

std::vector<PeopleScan> PeopleMerger::flush() {
  std::vector<PeopleScan> all;
  for (auto& [stamp, detections] : waiting_) {
    last_sent_ns_ = stamp;
    all.push_back(merged(stamp, std::move(detections)));
  }
  waiting_.clear();
  return all;
}

PeopleScan PeopleMerger::merged(std::int64_t stamp_ns, std::vector<PersonDetection2D> detections) const {
  // The most confident first, so that each kept detection is the best of those it absorbs.
  std::stable_sort(detections.begin(), detections.end(),
                   [](const PersonDetection2D& a, const PersonDetection2D& b) { return a.confidence > b.confidence; });
  PeopleScan scan{stamp_ns, {}};
  for (const PersonDetection2D& d : detections) {
    const bool near_kept = std::any_of(scan.detections.begin(), scan.detections.end(), [&](const PersonDetection2D& k) {
      return (k.position_m - d.position_m).norm() < options_.merge_radius_m;
    });
    if (!near_kept) scan.detections.push_back(d);
  }
  return scan;
}

}  // namespace semmap::fleet
