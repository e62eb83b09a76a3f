#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "semmap/registration/correlative_2d.hpp"
#include "semmap/registration/d2d_registration.hpp"

namespace semmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

Eigen::Isometry3d planar_T(double x, double y, double yaw) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation() = Eigen::Vector3d(x, y, 0);
  T.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  return T;
}

// An asymmetric room with a few walls inside, as a 2D laser sees it (z = 0).
PointCloud room(unsigned seed, int points_per_metre) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointCloud cloud;
  auto wall = [&](Eigen::Vector2d a, Eigen::Vector2d b) {
    const int n = static_cast<int>((b - a).norm() * points_per_metre);
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * u(rng);
      cloud.points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f);
    }
  };
  wall({-8, -5}, {9, -5});
  wall({9, -5}, {9, 4});
  wall({9, 4}, {-8, 6});
  wall({-8, 6}, {-8, -5});
  wall({-3, -1}, {2, -1});
  wall({2, -1}, {2, 3});
  wall({5, 1}, {7, 3});
  return cloud;
}

double yaw_of(const Eigen::Isometry3d& T) { return std::atan2(T.linear()(1, 0), T.linear()(0, 0)); }

TEST(Correlative2D, FindsAPoseAWholeScanOffTheGuessAndD2DRefinesIt) {
  const PointCloud map = room(1, 200);
  const Eigen::Isometry3d T_true = planar_T(1.2, -0.7, 40.0 * kPi / 180.0);
  PointCloud scan;
  for (const auto& p : room(2, 20).points) scan.points.push_back((T_true.inverse().cast<float>() * p));
  const LikelihoodGrid2D raster(map, CorrelativeOptions{});
  const CorrelativeResult match = correlative_match_2d(scan, raster, Eigen::Isometry3d::Identity());
  ASSERT_TRUE(match.found);
  // Within one search step (0.1 m, 1 deg) of the truth.
  EXPECT_LT((match.T_map_scan.translation() - T_true.translation()).norm(), 0.15);
  EXPECT_LT(std::abs(yaw_of(match.T_map_scan) - yaw_of(T_true)), 1.5 * kPi / 180.0);
  EXPECT_GT(match.score, 0.5);

  RegistrationOptions planar;
  planar.planar = true;
  planar.min_points_per_cell = 3;
  const RegistrationResult from_match = register_d2d(scan, map, match.T_map_scan, planar);
  EXPECT_LT((from_match.T_target_source.translation() - T_true.translation()).norm(), 0.03);
  EXPECT_LT(std::abs(yaw_of(from_match.T_target_source) - yaw_of(T_true)), 0.3 * kPi / 180.0);
}

// Branch and bound is exact: over scans far off the guess and windows as wide as the 2D laser
// defaults', it finds the pose the exhaustive search finds, with the same score, scoring a fraction
// of the poses.
TEST(Correlative2D, BranchAndBoundFindsTheExhaustiveOptimum) {
  const PointCloud map = room(4, 60);
  CorrelativeOptions exhaustive;
  exhaustive.window_xy_m = 2.0;
  exhaustive.window_yaw_rad = 1.6;
  exhaustive.yaw_step_rad = 0.05;
  CorrelativeOptions bnb = exhaustive;
  exhaustive.branch_and_bound = false;
  const LikelihoodGrid2D raster_exhaustive(map, exhaustive), raster_bnb(map, bnb);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> offset(-1.8, 1.8), turn(-1.5, 1.5);
  for (int trial = 0; trial < 4; ++trial) {
    const Eigen::Isometry3d T_true = planar_T(offset(rng), offset(rng), turn(rng));
    PointCloud scan;
    for (const auto& p : room(10 + static_cast<unsigned>(trial), 8).points) scan.points.push_back(T_true.inverse().cast<float>() * p);
    const Eigen::Isometry3d guess = planar_T(0.3 * trial - 0.8, 0.1, 0.2 * trial - 0.5);
    const CorrelativeResult a = correlative_match_2d(scan, raster_exhaustive, guess);
    const CorrelativeResult b = correlative_match_2d(scan, raster_bnb, guess);
    ASSERT_TRUE(a.found && b.found);
    EXPECT_NEAR(a.score, b.score, 1e-9) << "trial " << trial;
    EXPECT_LT((a.T_map_scan.translation() - b.T_map_scan.translation()).norm(), 1e-9) << "trial " << trial;
    EXPECT_NEAR(yaw_of(a.T_map_scan), yaw_of(b.T_map_scan), 1e-9) << "trial " << trial;
    EXPECT_LT(b.poses_scored * 20, a.poses_scored) << "trial " << trial;
  }
}

// Two identical pillars 4 m apart in a corridor: a scan of one of them fits the other as well.
// The candidates are the best pose, then the best pose outside min_separation of it; both are the
// exhaustive search's and the first is correlative_match_2d's.
TEST(Correlative2D, CandidatesShowTheSecondPlaceAScanFits) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointCloud map, scan;
  auto square = [&](PointCloud& cloud, double cx, double cy, int n) {
    for (int i = 0; i < n; ++i) {
      const double t = u(rng) * 4.0, side = std::floor(t), f = t - side;
      const double x = side == 0 ? f : side == 1 ? 1.0 : side == 2 ? 1.0 - f : 0.0;
      const double y = side == 0 ? 0.0 : side == 1 ? f : side == 2 ? 1.0 : 1.0 - f;
      cloud.points.emplace_back(static_cast<float>(cx + 0.5 * x), static_cast<float>(cy + 0.5 * y), 0.f);
    }
  };
  square(map, -2.25, -0.25, 200);
  square(map, 1.75, -0.25, 200);
  square(scan, -0.25, -0.25, 40);  // the pillar at x = 2 seen from (2, 0): either one fits
  CorrelativeOptions exhaustive;
  exhaustive.window_xy_m = 3.0;
  exhaustive.window_yaw_rad = 0.3;
  exhaustive.yaw_step_rad = 0.05;
  exhaustive.guess_penalty = 0.0;
  CorrelativeOptions bnb = exhaustive;
  exhaustive.branch_and_bound = false;
  const LikelihoodGrid2D raster_exhaustive(map, exhaustive), raster_bnb(map, bnb);
  CorrelativeCandidateOptions two;
  two.count = 2;
  two.min_separation_m = 1.0;
  const Eigen::Isometry3d guess = planar_T(0.2, 0.0, 0.0);  // midway, a little nearer x = 2
  const auto a = correlative_candidates_2d(scan, raster_exhaustive, guess, two);
  const auto b = correlative_candidates_2d(scan, raster_bnb, guess, two);
  ASSERT_EQ(a.size(), 2u);
  ASSERT_EQ(b.size(), 2u);
  for (std::size_t k = 0; k < 2; ++k) {
    EXPECT_NEAR(a[k].objective, b[k].objective, 1e-9) << k;
    EXPECT_LT((a[k].T_map_scan.translation() - b[k].T_map_scan.translation()).norm(), 1e-9) << k;
  }
  std::vector<double> x = {b[0].T_map_scan.translation().x(), b[1].T_map_scan.translation().x()};
  std::sort(x.begin(), x.end());
  EXPECT_NEAR(x[0], -2.0, 0.15);
  EXPECT_NEAR(x[1], 2.0, 0.15);
  EXPECT_GE(b[0].objective, b[1].objective);
  EXPECT_GT(b[1].score, 0.8);  // the second place fits as well: the scan is ambiguous
  const CorrelativeResult single = correlative_match_2d(scan, raster_bnb, guess);
  EXPECT_LT((single.T_map_scan.translation() - b[0].T_map_scan.translation()).norm(), 1e-9);
  EXPECT_NEAR(single.objective, b[0].objective, 1e-12);

  // A gap bound prunes the later searches and changes no answer within it.
  ASSERT_GT(b[0].objective, b[1].objective);
  CorrelativeCandidateOptions within = two;
  within.max_objective_gap = b[0].objective - b[1].objective + 1e-9;
  const auto c = correlative_candidates_2d(scan, raster_bnb, guess, within);
  ASSERT_EQ(c.size(), 2u);
  EXPECT_LT((c[1].T_map_scan.translation() - b[1].T_map_scan.translation()).norm(), 1e-9);
  EXPECT_LT(c[1].poses_scored, b[1].poses_scored);
  within.max_objective_gap = b[0].objective - b[1].objective - 1e-9;
  EXPECT_EQ(correlative_candidates_2d(scan, raster_bnb, guess, within).size(), 1u);

  CorrelativeCandidateOptions many = two;
  many.count = 1000;
  many.min_separation_m = 10.0;  // the whole window is near the first answer: nothing is left
  many.min_separation_rad = 1.0;
  EXPECT_EQ(correlative_candidates_2d(scan, raster_bnb, guess, many).size(), 1u);
  EXPECT_TRUE(correlative_candidates_2d(PointCloud{}, raster_bnb, guess, two).empty());
  CorrelativeCandidateOptions bad = two;
  bad.count = 0;
  ASSERT_TRUE(bad.Validate());
  EXPECT_EQ(bad.Validate()->field, "count");
  EXPECT_THROW(correlative_candidates_2d(scan, raster_bnb, guess, bad), std::invalid_argument);
}

TEST(Correlative2D, EmptyInputsAndBadOptions) {
  const LikelihoodGrid2D empty_map(PointCloud{}, CorrelativeOptions{});
  EXPECT_TRUE(empty_map.empty());
  EXPECT_FALSE(correlative_match_2d(room(3, 10), empty_map, Eigen::Isometry3d::Identity()).found);
  const LikelihoodGrid2D map(room(3, 50), CorrelativeOptions{});
  EXPECT_FALSE(correlative_match_2d(PointCloud{}, map, Eigen::Isometry3d::Identity()).found);
  CorrelativeOptions bad;
  bad.cell_m = 0.0;
  ASSERT_TRUE(bad.Validate());
  EXPECT_EQ(bad.Validate()->field, "cell_m");
  EXPECT_THROW(LikelihoodGrid2D(room(3, 10), bad), std::invalid_argument);
}

}  // namespace
}  // namespace semmap
