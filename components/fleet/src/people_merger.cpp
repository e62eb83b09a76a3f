#include "semmap/fleet/people_merger.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace semmap::fleet {

std::optional<OptionError> PeopleMergeOptions::Validate() const {
  if (auto e = require_non_negative("reorder_window_s", reorder_window_s)) return e;
  if (auto e = require_non_negative("merge_radius_m", merge_radius_m)) return e;
  if (!std::isfinite(reorder_window_s)) return OptionError{"reorder_window_s", "must be finite"};
  if (!std::isfinite(merge_radius_m)) return OptionError{"merge_radius_m", "must be finite"};
  return std::nullopt;
}

PeopleMerger::PeopleMerger(const PeopleMergeOptions& options) : options_(options) {
  if (auto e = options_.Validate()) throw std::invalid_argument("people merge: " + e->field + ": " + e->rule);
}

void PeopleMerger::add(std::int64_t stamp_ns, const std::vector<PersonDetection2D>& detections) {
  if (last_sent_ns_ && stamp_ns <= *last_sent_ns_) {
    ++dropped_late_;
    return;
  }
  std::vector<PersonDetection2D>& scan = waiting_[stamp_ns];
  scan.insert(scan.end(), detections.begin(), detections.end());
  newest_ns_ = std::max(newest_ns_.value_or(stamp_ns), stamp_ns);
}

std::vector<PeopleScan> PeopleMerger::take_ready() {
  std::vector<PeopleScan> ready;
  if (!newest_ns_) return ready;
  const auto window_ns = static_cast<std::int64_t>(std::llround(options_.reorder_window_s * 1e9));
  while (!waiting_.empty() && waiting_.begin()->first <= *newest_ns_ - window_ns) {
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
