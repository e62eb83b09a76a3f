#pragma once
// Evaluation of detected pick-slots against ground truth (the simulator's, or a surveyed one):
// a one-to-one matching of slot centres, then precision, recall and F1. Method:
// docs/methods/shelves.md, section "Evaluation".

#include <cstddef>
#include <optional>
#include <vector>

#include "semmap/core/options.hpp"
#include "semmap/core/pick_slots.hpp"

namespace semmap::shelves {

struct SlotEvaluationOptions {
  // A detection and a truth slot may match when their centres are at most this far apart in x-y.
  double max_distance_m = 0.4;
  // false: truth slots not in production are "don't care" (a detection on one is neither right
  // nor wrong, and missing one is no error); true: every truth slot counts as a production one.
  bool count_not_in_production = false;

  std::optional<OptionError> Validate() const;  // max_distance_m finite and > 0
};

struct SlotMatch {
  std::size_t detected = 0;  // index into the detected slots
  std::size_t truth = 0;     // index into the truth slots
  double distance_m = 0.0;   // x-y distance of the centres
};

struct SlotEvaluation {
  std::size_t true_positives = 0;      // detections matched to a counted truth slot
  std::size_t false_positives = 0;     // detections matched to nothing
  std::size_t false_negatives = 0;     // counted truth slots matched to nothing
  std::size_t ignored_detections = 0;  // detections matched to a don't-care truth slot
  // precision = TP / (TP + FP), recall = TP / (TP + FN), f1 = 2 P R / (P + R); each is 0 when its
  // denominator is 0, except that with nothing to find and nothing found (TP + FP + FN = 0) all
  // three are 1: a detector that correctly reports no slots is perfect, not useless.
  double precision = 0.0;
  double recall = 0.0;
  double f1 = 0.0;
  std::vector<SlotMatch> matches;               // every matched pair (don't-care ones too), by distance
  std::vector<std::size_t> unmatched_detected;  // the false positives, by index
  std::vector<std::size_t> unmatched_truth;     // the false negatives, by index (counted slots only)
};

// Matching: every (detected, truth) pair within max_distance_m is a candidate; candidates are
// taken in order of increasing distance (ties by detected, then truth index) whenever both slots
// are still free. The truth slots of all kinds take part, so a detection on a don't-care slot is
// absorbed there instead of becoming a false positive.
//
// Why greedy is optimal here: if every two truth centres are MORE than 2 * max_distance_m apart,
// no detection has two truth slots within max_distance_m (triangle inequality), so the candidate
// pairs form disjoint stars, one per truth slot; any matching takes at most one pair per star, and
// greedy takes exactly one, the nearest. It therefore finds a maximum matching (the most true
// positives) with the least distance per truth slot, the same as the Hungarian method would.
// Pallet places are at least one pallet width (0.8 m) apart, which is exactly 2 * 0.4 m: the one
// exception is a detection exactly halfway between two adjacent slots, where a tie can cost a
// match (a measure-zero case; the evaluation stays well defined by the tie order). With
// max_distance_m > half the truth spacing the result is still a valid matching, but no longer
// necessarily the largest.
//
// Throws std::invalid_argument naming the field when options.Validate() fails.
SlotEvaluation evaluate_slots(const std::vector<PickSlot>& detected, const std::vector<PickSlot>& truth,
                              const SlotEvaluationOptions& options = {});

}  // namespace semmap::shelves
