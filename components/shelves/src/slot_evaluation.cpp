#include "semmap/shelves/slot_evaluation.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <tuple>

namespace semmap::shelves {

std::optional<OptionError> SlotEvaluationOptions::Validate() const {
  if (!std::isfinite(max_distance_m)) return OptionError{"max_distance_m", "must be finite"};
  return require_positive("max_distance_m", max_distance_m);
}

namespace {

double ratio_or_zero(std::size_t numerator, std::size_t denominator) {
  return denominator == 0 ? 0.0 : static_cast<double>(numerator) / static_cast<double>(denominator);
}

}  // namespace

SlotEvaluation evaluate_slots(const std::vector<PickSlot>& detected, const std::vector<PickSlot>& truth,
                              const SlotEvaluationOptions& options) {
  if (auto e = options.Validate()) throw std::invalid_argument("slot evaluation: " + e->field + ": " + e->rule);
  const auto counted = [&](std::size_t t) { return options.count_not_in_production || truth[t].in_production; };

  // All pairs: a map has a few thousand slots at most, so n * m stays small next to detection.
  std::vector<SlotMatch> candidates;
  for (std::size_t d = 0; d < detected.size(); ++d) {
    for (std::size_t t = 0; t < truth.size(); ++t) {
      const double distance = (detected[d].center_m.head<2>() - truth[t].center_m.head<2>()).norm();
      if (distance <= options.max_distance_m) candidates.push_back({d, t, distance});
    }
  }
  std::sort(candidates.begin(), candidates.end(), [](const SlotMatch& a, const SlotMatch& b) {
    return std::tie(a.distance_m, a.detected, a.truth) < std::tie(b.distance_m, b.detected, b.truth);
  });

  SlotEvaluation result;
  std::vector<bool> detected_taken(detected.size(), false), truth_taken(truth.size(), false);
  for (const SlotMatch& c : candidates) {
    if (detected_taken[c.detected] || truth_taken[c.truth]) continue;
    detected_taken[c.detected] = truth_taken[c.truth] = true;
    result.matches.push_back(c);
    if (counted(c.truth)) {
      ++result.true_positives;
    } else {
      ++result.ignored_detections;
    }
  }
  for (std::size_t d = 0; d < detected.size(); ++d) {
    if (!detected_taken[d]) result.unmatched_detected.push_back(d);
  }
  for (std::size_t t = 0; t < truth.size(); ++t) {
    if (!truth_taken[t] && counted(t)) result.unmatched_truth.push_back(t);
  }
  result.false_positives = result.unmatched_detected.size();
  result.false_negatives = result.unmatched_truth.size();

  const std::size_t tp = result.true_positives, fp = result.false_positives, fn = result.false_negatives;
  if (tp + fp + fn == 0) {
    result.precision = result.recall = result.f1 = 1.0;
  } else {
    result.precision = ratio_or_zero(tp, tp + fp);
    result.recall = ratio_or_zero(tp, tp + fn);
    // 2 P R / (P + R) = 2 TP / (2 TP + FP + FN), which needs no special case for P + R = 0.
    result.f1 = ratio_or_zero(2 * tp, 2 * tp + fp + fn);
  }
  return result;
}

}  // namespace semmap::shelves
