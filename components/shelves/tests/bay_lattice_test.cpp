#include <gtest/gtest.h>

#include <random>

#include "semmap/shelves/bay_lattice.hpp"

namespace semmap::shelves {
namespace {

TEST(BayLattice, FindsTheSpacingAndTheBaysOfARegularRow) {
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.02);
  std::vector<double> u;
  for (int k = 0; k <= 5; ++k) u.push_back(1.3 + 3.0 * k + noise(rng));
  const auto lattice = fit_bay_lattice(u, BayLatticeOptions{});
  ASSERT_TRUE(lattice);
  EXPECT_NEAR(lattice->spacing_m, 3.0, 0.02);  // least squares over six poles with 2 cm noise
  EXPECT_NEAR(lattice->phase_m, 1.3, 0.04);
  EXPECT_EQ(lattice->bays(), 5);
  EXPECT_EQ(lattice->poles_on, 6u);
}

TEST(BayLattice, InfersHiddenPolesAndLeavesPoleLikeThingsBesideTheRackOff) {
  // Poles at 0, 3, 9, 15 (6 and 12 hidden by goods); a goods edge at 4.9, a column 0.7 m past the end.
  const std::vector<double> u = {0.0, 3.0, 4.9, 9.0, 15.0, 15.7};
  const auto lattice = fit_bay_lattice(u, BayLatticeOptions{});
  ASSERT_TRUE(lattice);
  EXPECT_NEAR(lattice->spacing_m, 3.0, 1e-9);
  EXPECT_EQ(lattice->bays(), 5);
  EXPECT_EQ(lattice->poles_on, 4u);
  EXPECT_EQ(lattice->on_lattice, (std::vector<bool>{true, true, false, true, true, false}));
}

TEST(BayLattice, PrefersTheLargestSpacingThatExplainsThePoles) {
  // Half the spacing (1.5 m) fits every pole too, and so does a third; 3 m is the bay.
  const std::vector<double> u = {0.0, 3.0, 6.0, 9.0, 12.0};
  const auto lattice = fit_bay_lattice(u, BayLatticeOptions{});
  ASSERT_TRUE(lattice);
  EXPECT_NEAR(lattice->spacing_m, 3.0, 1e-9);
  EXPECT_EQ(lattice->bays(), 4);
}

TEST(BayLattice, TakesTheSitesSpacingWhenGiven) {
  const std::vector<double> u = {0.03, 1.83, 3.57, 5.43};
  const auto lattice = fit_bay_lattice(u, BayLatticeOptions{}, 1.8);
  ASSERT_TRUE(lattice);
  EXPECT_DOUBLE_EQ(lattice->spacing_m, 1.8);
  EXPECT_EQ(lattice->bays(), 3);
  EXPECT_NEAR(lattice->phase_m, 0.015, 1e-9);  // the mean offset of the four poles from 0, 1.8, 3.6, 5.4
}

TEST(BayLattice, NeedsTwoPolesOnOneLattice) {
  EXPECT_FALSE(fit_bay_lattice({}, BayLatticeOptions{}));
  EXPECT_FALSE(fit_bay_lattice({4.0}, BayLatticeOptions{}));
  EXPECT_FALSE(fit_bay_lattice({4.0, 4.05}, BayLatticeOptions{}));  // one pole seen twice is no bay
}

}  // namespace
}  // namespace semmap::shelves
