#include "semmap/shelves/slot_evaluation.hpp"

#include <limits>
#include <stdexcept>

#include <gtest/gtest.h>

namespace semmap::shelves {
namespace {

PickSlot slot(const std::string& id, double x, double y, bool in_production = true) {
  PickSlot s;
  s.id = id;
  s.rack = "A";
  s.side = "left";
  s.center_m = {x, y, 0.0};
  s.in_production = in_production;
  return s;
}

// A row of truth slots 0.8 m apart along x, like one rack side.
std::vector<PickSlot> row(int n, double y = 0.0) {
  std::vector<PickSlot> slots;
  for (int i = 0; i < n; ++i) slots.push_back(slot("t" + std::to_string(i), 0.8 * i, y));
  return slots;
}

TEST(SlotEvaluation, PerfectDetectionScoresOne) {
  const auto truth = row(5);
  const SlotEvaluation e = evaluate_slots(truth, truth);
  EXPECT_EQ(e.true_positives, 5u);
  EXPECT_EQ(e.false_positives, 0u);
  EXPECT_EQ(e.false_negatives, 0u);
  EXPECT_EQ(e.ignored_detections, 0u);
  EXPECT_DOUBLE_EQ(e.precision, 1.0);
  EXPECT_DOUBLE_EQ(e.recall, 1.0);
  EXPECT_DOUBLE_EQ(e.f1, 1.0);
  ASSERT_EQ(e.matches.size(), 5u);
  for (const SlotMatch& m : e.matches) {
    EXPECT_EQ(m.detected, m.truth);
    EXPECT_DOUBLE_EQ(m.distance_m, 0.0);
  }
}

TEST(SlotEvaluation, CountsMissesAndSpuriousDetectionsExactly) {
  const auto truth = row(6);  // x = 0, 0.8, ..., 4.0
  // t0 found 0.3 m off, t1 found 0.1 m off, t2 missed, t3 found only 0.5 m off across the row (too
  // far, and over 0.9 m from t4), t4 and
  // t5 found at 0.39 m in y, one far-away detection.
  const std::vector<PickSlot> detected = {slot("d0", 0.3, 0.0), slot("d1", 0.8, 0.1), slot("d2", 2.4, 0.5),
                                          slot("d3", 3.2, 0.39), slot("d4", 4.0, -0.39), slot("d5", 20.0, 20.0)};
  const SlotEvaluation e = evaluate_slots(detected, truth);
  EXPECT_EQ(e.true_positives, 4u);   // d0-t0, d1-t1, d3-t4, d4-t5
  EXPECT_EQ(e.false_positives, 2u);  // d2, d5
  EXPECT_EQ(e.false_negatives, 2u);  // t2, t3
  EXPECT_EQ(e.unmatched_detected, (std::vector<std::size_t>{2, 5}));
  EXPECT_EQ(e.unmatched_truth, (std::vector<std::size_t>{2, 3}));
  EXPECT_DOUBLE_EQ(e.precision, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(e.recall, 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(e.f1, 4.0 / 6.0);
  // Matches come by increasing distance.
  ASSERT_EQ(e.matches.size(), 4u);
  EXPECT_EQ(e.matches[0].detected, 1u);
  EXPECT_NEAR(e.matches[0].distance_m, 0.1, 1e-12);
}

TEST(SlotEvaluation, OnlyTheHeightIsIgnoredInTheDistance) {
  std::vector<PickSlot> detected = {slot("d", 0.0, 0.0)};
  detected[0].center_m.z() = 3.0;
  const SlotEvaluation e = evaluate_slots(detected, row(1));
  EXPECT_EQ(e.true_positives, 1u);
  EXPECT_DOUBLE_EQ(e.matches.at(0).distance_m, 0.0);
}

TEST(SlotEvaluation, MatchingIsOneToOneNearestFirst) {
  const auto truth = row(1);
  // Two detections on one slot: the nearer matches, the other is a false positive.
  const std::vector<PickSlot> detected = {slot("far", 0.3, 0.0), slot("near", -0.1, 0.0)};
  const SlotEvaluation e = evaluate_slots(detected, truth);
  EXPECT_EQ(e.true_positives, 1u);
  EXPECT_EQ(e.false_positives, 1u);
  EXPECT_EQ(e.false_negatives, 0u);
  ASSERT_EQ(e.matches.size(), 1u);
  EXPECT_EQ(e.matches[0].detected, 1u);
  EXPECT_EQ(e.unmatched_detected, (std::vector<std::size_t>{0}));
  EXPECT_DOUBLE_EQ(e.precision, 0.5);
  EXPECT_DOUBLE_EQ(e.recall, 1.0);
  EXPECT_DOUBLE_EQ(e.f1, 2.0 / 3.0);
}

TEST(SlotEvaluation, TheRadiusIsInclusiveAndAnOption) {
  const std::vector<PickSlot> detected = {slot("d", 0.25, 0.0)};  // exact in binary
  SlotEvaluationOptions options;
  options.max_distance_m = 0.25;
  EXPECT_EQ(evaluate_slots(detected, row(1), options).true_positives, 1u);
  options.max_distance_m = 0.2;
  const SlotEvaluation e = evaluate_slots(detected, row(1), options);
  EXPECT_EQ(e.true_positives, 0u);
  EXPECT_EQ(e.false_positives, 1u);
  EXPECT_EQ(e.false_negatives, 1u);
  EXPECT_DOUBLE_EQ(e.precision, 0.0);
  EXPECT_DOUBLE_EQ(e.recall, 0.0);
  EXPECT_DOUBLE_EQ(e.f1, 0.0);
}

TEST(SlotEvaluation, SlotsNotInProductionAreDontCareUnlessCounted) {
  std::vector<PickSlot> truth = row(4);
  truth[2].in_production = false;
  truth[3].in_production = false;
  // t0 found, t1 missed, t2 (unused) found, t3 (unused) missed, one spurious detection.
  const std::vector<PickSlot> detected = {slot("d0", 0.0, 0.0), slot("d1", 1.6, 0.0), slot("d2", 9.0, 0.0)};
  const SlotEvaluation e = evaluate_slots(detected, truth);
  EXPECT_EQ(e.true_positives, 1u);
  EXPECT_EQ(e.false_positives, 1u);
  EXPECT_EQ(e.false_negatives, 1u);  // t1 only: t3 is never a miss
  EXPECT_EQ(e.ignored_detections, 1u);
  EXPECT_EQ(e.unmatched_truth, (std::vector<std::size_t>{1}));
  EXPECT_EQ(e.unmatched_detected, (std::vector<std::size_t>{2}));
  EXPECT_EQ(e.matches.size(), 2u);
  EXPECT_DOUBLE_EQ(e.precision, 0.5);
  EXPECT_DOUBLE_EQ(e.recall, 0.5);

  SlotEvaluationOptions all;
  all.count_not_in_production = true;
  const SlotEvaluation c = evaluate_slots(detected, truth, all);
  EXPECT_EQ(c.true_positives, 2u);
  EXPECT_EQ(c.false_positives, 1u);
  EXPECT_EQ(c.false_negatives, 2u);
  EXPECT_EQ(c.ignored_detections, 0u);
  EXPECT_EQ(c.unmatched_truth, (std::vector<std::size_t>{1, 3}));
  EXPECT_DOUBLE_EQ(c.precision, 2.0 / 3.0);
  EXPECT_DOUBLE_EQ(c.recall, 0.5);
  EXPECT_DOUBLE_EQ(c.f1, 2.0 * 2 / (2.0 * 2 + 1 + 2));
}

TEST(SlotEvaluation, EmptyCasesFollowTheStatedConvention) {
  const SlotEvaluation nothing = evaluate_slots({}, {});
  EXPECT_EQ(nothing.true_positives + nothing.false_positives + nothing.false_negatives, 0u);
  EXPECT_DOUBLE_EQ(nothing.precision, 1.0);
  EXPECT_DOUBLE_EQ(nothing.recall, 1.0);
  EXPECT_DOUBLE_EQ(nothing.f1, 1.0);

  const SlotEvaluation none_found = evaluate_slots({}, row(3));
  EXPECT_EQ(none_found.false_negatives, 3u);
  EXPECT_DOUBLE_EQ(none_found.precision, 0.0);  // 0 / 0
  EXPECT_DOUBLE_EQ(none_found.recall, 0.0);
  EXPECT_DOUBLE_EQ(none_found.f1, 0.0);

  const SlotEvaluation nothing_there = evaluate_slots(row(2), {});
  EXPECT_EQ(nothing_there.false_positives, 2u);
  EXPECT_DOUBLE_EQ(nothing_there.precision, 0.0);
  EXPECT_DOUBLE_EQ(nothing_there.recall, 0.0);  // 0 / 0
  EXPECT_DOUBLE_EQ(nothing_there.f1, 0.0);

  // Only don't-care truth, and the one detection on it: nothing to find, nothing wrong.
  std::vector<PickSlot> unused = row(1);
  unused[0].in_production = false;
  const SlotEvaluation only_unused = evaluate_slots(row(1), unused);
  EXPECT_EQ(only_unused.ignored_detections, 1u);
  EXPECT_DOUBLE_EQ(only_unused.f1, 1.0);
}

TEST(SlotEvaluation, GreedyFindsTheLargestMatchingWhenTruthIsSpacedOverTwiceTheRadius) {
  // Truth 0.9 m apart (> 2 * 0.4 m); detections crowd between them. Each detection reaches one
  // truth slot at most, so greedy matches every truth slot that has a detection within reach.
  std::vector<PickSlot> truth;
  for (int i = 0; i < 4; ++i) truth.push_back(slot("t" + std::to_string(i), 0.9 * i, 0.0));
  const std::vector<PickSlot> detected = {slot("a", 0.35, 0.0), slot("b", 0.55, 0.0), slot("c", 1.2, 0.0),
                                          slot("d", 1.45, 0.0), slot("e", 2.7, 0.0)};
  const SlotEvaluation e = evaluate_slots(detected, truth);
  EXPECT_EQ(e.true_positives, 4u);  // e-t3 0.0, c-t1 0.3, a-t0 0.35, d-t2 0.35; b loses t1 to c
  EXPECT_EQ(e.false_positives, 1u);
  EXPECT_EQ(e.unmatched_detected, (std::vector<std::size_t>{1}));
  EXPECT_EQ(e.false_negatives, 0u);
}

TEST(SlotEvaluation, AtExactlyTwiceTheRadiusATieCanCostAMatch) {
  // The exception the header states: truth 1 m apart, radius 0.5 m, a detection exactly halfway.
  // Every candidate is at 0.5 m; the tie order gives d0 to t0, so d1 (which reaches t0 only)
  // stays unmatched, where d0-t1 and d1-t0 would have matched both.
  const std::vector<PickSlot> truth = {slot("t0", 0.0, 0.0), slot("t1", 1.0, 0.0)};
  const std::vector<PickSlot> detected = {slot("d0", 0.5, 0.0), slot("d1", -0.5, 0.0)};
  SlotEvaluationOptions options;
  options.max_distance_m = 0.5;
  const SlotEvaluation e = evaluate_slots(detected, truth, options);
  EXPECT_EQ(e.true_positives, 1u);
  EXPECT_EQ(e.false_positives, 1u);
  EXPECT_EQ(e.false_negatives, 1u);
}

TEST(SlotEvaluation, RejectsABadRadius) {
  SlotEvaluationOptions options;
  options.max_distance_m = 0.0;
  EXPECT_TRUE(options.Validate().has_value());
  EXPECT_THROW(evaluate_slots({}, {}, options), std::invalid_argument);
  options.max_distance_m = std::numeric_limits<double>::infinity();
  EXPECT_EQ(options.Validate()->field, "max_distance_m");
  EXPECT_TRUE(SlotEvaluationOptions{}.Validate() == std::nullopt);
}

}  // namespace
}  // namespace semmap::shelves
