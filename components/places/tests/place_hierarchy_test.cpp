#include "semmap/places/place_hierarchy.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <set>

namespace semmap::places {
namespace {

// Two tight groups of 2D points 1.0 apart (spread within a group 0.02), with `per_group` each.
std::vector<Eigen::VectorXd> two_groups(int per_group) {
  std::vector<Eigen::VectorXd> d;
  for (int g = 0; g < 2; ++g) {
    for (int i = 0; i < per_group; ++i) {
      Eigen::VectorXd v(2);
      v << g + 0.02 * std::cos(i * 1.3), 0.02 * std::sin(i * 1.3);
      d.push_back(v);
    }
  }
  return d;
}

TEST(PlaceHierarchy, RejectsNonPositiveDelta) {
  const auto d = two_groups(3);
  for (double delta : {0.0, -1.0, std::nan("")}) {
    try {
      categorise_places(d, delta);
      FAIL() << "delta " << delta << " accepted";
    } catch (const std::invalid_argument& e) {
      EXPECT_NE(std::string(e.what()).find("delta"), std::string::npos) << e.what();
    }
  }
}

TEST(PlaceHierarchy, RejectsDescriptorsOfDifferentSizes) {
  EXPECT_THROW(categorise_places({Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(3)}, 0.1), std::invalid_argument);
}

TEST(PlaceHierarchy, NoScanNoCategory) {
  const PlaceCategories c = categorise_places({}, 0.1);
  EXPECT_EQ(c.category_count(), 0);
  EXPECT_TRUE(c.nodes.empty());
}

TEST(PlaceHierarchy, OneScanIsOneCategoryWithAnEmptyPath) {
  const PlaceCategories c = categorise_places({Eigen::VectorXd::Ones(4)}, 1e-9);
  ASSERT_EQ(c.category_count(), 1);
  EXPECT_EQ(c.category_of_scan, std::vector<int>{0});
  EXPECT_TRUE(c.path_of_scan[0].empty());
}

TEST(PlaceHierarchy, DuplicateScansStayTogetherAtAnyDelta) {
  std::vector<Eigen::VectorXd> d(5, Eigen::VectorXd::Constant(3, 0.25));
  d.push_back(Eigen::VectorXd::Zero(3));
  const PlaceCategories c = categorise_places(d, 1e-12);
  EXPECT_EQ(c.category_count(), 2);
  for (int i = 1; i < 5; ++i) EXPECT_EQ(c.category_of_scan[static_cast<std::size_t>(i)], c.category_of_scan[0]);
  EXPECT_NE(c.category_of_scan[5], c.category_of_scan[0]);
}

TEST(PlaceHierarchy, DeltaBetweenWithinAndBetweenGroupDistancesFindsTheGroups) {
  const auto d = two_groups(10);
  const PlaceCategories c = categorise_places(d, 0.5);  // groups 1.0 apart, spread 0.02
  ASSERT_EQ(c.category_count(), 2);
  for (int i = 0; i < 10; ++i) {
    EXPECT_EQ(c.category_of_scan[static_cast<std::size_t>(i)], c.category_of_scan[0]);
    EXPECT_EQ(c.category_of_scan[static_cast<std::size_t>(10 + i)], c.category_of_scan[10]);
  }
  EXPECT_NE(c.category_of_scan[0], c.category_of_scan[10]);
  EXPECT_NEAR(c.nodes[0].split_distance, 1.0, 0.05);  // the group centres, within their spread
  EXPECT_EQ(c.path_of_scan[0].size(), 1u);
  EXPECT_EQ(categorise_places(d, 2.0).category_count(), 1);  // above the largest split: one
}

TEST(PlaceHierarchy, TinyDeltaGivesOneCategoryPerDistinctScan) {
  const auto d = two_groups(8);  // the 8 angles i * 1.3 rad give distinct points
  const PlaceCategories c = categorise_places(d, 1e-9);
  EXPECT_EQ(c.category_count(), 16);
  EXPECT_EQ(std::set<int>(c.category_of_scan.begin(), c.category_of_scan.end()).size(), 16u);
}

TEST(PlaceHierarchy, SmallerDeltaNeverGivesFewerCategoriesHere) {
  const auto d = two_groups(12);
  int previous = 0;
  for (double delta : {3.0, 1.0, 0.5, 0.03, 0.01, 0.001}) {
    const int count = categorise_places(d, delta).category_count();
    EXPECT_GE(count, previous) << delta;
    previous = count;
  }
  EXPECT_EQ(previous, 24);
}

TEST(PlaceHierarchy, IsDeterministicAndCutEqualsCategorisingAgain) {
  const auto d = two_groups(12);
  const PlaceCategories fine = categorise_places(d, 1e-6);
  EXPECT_EQ(categorise_places(d, 1e-6).category_of_scan, fine.category_of_scan);
  for (double delta : {0.01, 0.03, 0.5}) {
    const PlaceCategories cut = cut_places(fine, delta), again = categorise_places(d, delta);
    EXPECT_EQ(cut.category_of_scan, again.category_of_scan) << delta;
    EXPECT_EQ(cut.path_of_scan, again.path_of_scan) << delta;
  }
  EXPECT_THROW(cut_places(categorise_places(d, 0.5), 0.1), std::invalid_argument);
}

TEST(PlaceHierarchy, DeltaForCategoryCountGivesThatCount) {
  const auto d = two_groups(12);
  const PlaceCategories fine = categorise_places(d, 1e-6);
  const double delta2 = delta_for_category_count(fine, 2);
  ASSERT_GT(delta2, 0.0);
  EXPECT_EQ(cut_places(fine, delta2).category_count(), 2);
  EXPECT_EQ(cut_places(fine, delta_for_category_count(fine, 1)).category_count(), 1);
  EXPECT_LT(delta_for_category_count(fine, 25), 0.0);  // more categories than scans
}

TEST(PlaceHierarchy, DeltaForCategoryCountIsInsideItsRangeNotOnTheEdge) {
  const auto d = two_groups(12);
  const PlaceCategories fine = categorise_places(d, 1e-6);
  const std::vector<double> splits = split_distances(fine);
  ASSERT_GE(splits.size(), 2u);
  // One category: above the root's split, with room; two: strictly between the two largest splits,
  // so the delta rounded to 4 digits (relative 5e-5, far less than the gap) still gives the count.
  EXPECT_GT(delta_for_category_count(fine, 1), splits[0] * 1.05);
  for (int count = 1; count <= 4; ++count) {
    const double delta = delta_for_category_count(fine, count);
    if (delta < 0) continue;
    for (double factor : {1.0 - 5e-5, 1.0 + 5e-5}) {
      EXPECT_EQ(cut_places(fine, delta * factor).category_count(), count) << count << " " << factor;
    }
  }
  const double delta2 = delta_for_category_count(fine, 2);
  EXPECT_GT(delta2, splits[1]);
  EXPECT_LT(delta2, splits[0]);
}

}  // namespace
}  // namespace semmap::places
