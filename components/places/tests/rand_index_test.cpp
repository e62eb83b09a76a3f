#include "semmap/places/rand_index.hpp"

#include <gtest/gtest.h>

namespace semmap::places {
namespace {

TEST(AdjustedRandIndex, MatchesAHandComputedExample) {
  // Contingency of a = {0,0,0,1,1,1} and b = {0,0,1,1,2,2}: rows (2,1,0), (0,1,2).
  // sum C(n_ij,2) = 1 + 1 = 2; rows: C(3,2)*2 = 6; columns: C(2,2)*3 = 3; C(6,2) = 15.
  // expected = 6 * 3 / 15 = 1.2; max = (6 + 3) / 2 = 4.5; ARI = (2 - 1.2) / (4.5 - 1.2) = 0.8 / 3.3.
  EXPECT_NEAR(adjusted_rand_index({0, 0, 0, 1, 1, 1}, {0, 0, 1, 1, 2, 2}), 0.8 / 3.3, 1e-12);
}

TEST(AdjustedRandIndex, IsOneForTheSamePartitionUnderOtherNames) {
  EXPECT_DOUBLE_EQ(adjusted_rand_index({0, 0, 1, 1, 2}, {7, 7, 3, 3, 5}), 1.0);
}

TEST(AdjustedRandIndex, IsNegativeForAnAntiCorrelatedSplit) {
  // Every pair together in a is apart in b and the other way round: worse than chance.
  EXPECT_LT(adjusted_rand_index({0, 0, 1, 1}, {0, 1, 0, 1}), 0.0);
}

TEST(AdjustedRandIndex, DegenerateInputs) {
  EXPECT_DOUBLE_EQ(adjusted_rand_index({}, {}), 1.0);
  EXPECT_DOUBLE_EQ(adjusted_rand_index({4}, {2}), 1.0);
  EXPECT_DOUBLE_EQ(adjusted_rand_index({1, 1, 1}, {0, 0, 0}), 1.0);
  EXPECT_THROW(adjusted_rand_index({1, 2}, {1}), std::invalid_argument);
}

TEST(LabelIds, NumbersLabelsInOrderOfFirstAppearance) {
  EXPECT_EQ(label_ids({"border", "in_aisle", "border", "out_of_aisle"}), (std::vector<int>{0, 1, 0, 2}));
}

}  // namespace
}  // namespace semmap::places
