#include <cmath>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "semmap/core/pcd.hpp"
#include "semmap/registration/d2d_registration.hpp"
#include "semmap/registration/ndt_grid.hpp"

namespace semmap {
namespace {

constexpr double kPi = 3.14159265358979323846;

double rotation_error_deg(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return Eigen::AngleAxisd(a.linear().transpose() * b.linear()).angle() * 180.0 / kPi;
}
double translation_error(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return (a.translation() - b.translation()).norm();
}

PointCloud transformed(const PointCloud& c, const Eigen::Isometry3d& T) {
  PointCloud out = c;
  for (auto& p : out.points) p = (T * p.cast<double>()).cast<float>();
  return out;
}

// Several planes (floor, walls, a box) and poles, points drawn uniformly with small noise.
PointCloud structured_scene(unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  PointCloud c;
  auto add = [&](const Eigen::Vector3d& p) {
    c.points.push_back((p + Eigen::Vector3d(noise(rng), noise(rng), noise(rng))).cast<float>());
  };
  // A sparse floor: a dense, uniformly sampled plane makes cells of both scans grid-aligned copies,
  // which pulls D2D toward the identity (grid aliasing), as lidar ground rings do on real data.
  for (int i = 0; i < 3000; ++i) add({-15 + 30 * u(rng), -10 + 20 * u(rng), 0.0});
  for (int i = 0; i < 8000; ++i) add({-15 + 30 * u(rng), 10.0, 4 * u(rng)});              // wall y = 10
  for (int i = 0; i < 6000; ++i) add({-15.0, -10 + 20 * u(rng), 4 * u(rng)});              // wall x = -15
  for (int i = 0; i < 3000; ++i) add({3 + 2 * u(rng), -4.0, 2 * u(rng)});                  // box face
  for (int i = 0; i < 3000; ++i) add({3.0, -4 + 3 * u(rng), 2 * u(rng)});                  // box face
  for (int i = 0; i < 3000; ++i) add({3 + 2 * u(rng), -4 + 3 * u(rng), 2.0});              // box top
  const Eigen::Vector2d poles[] = {{-5, 3}, {6, 6}, {0, -7}, {9, -2}, {-9, -6}};
  for (const auto& pole : poles)
    for (int i = 0; i < 800; ++i) {
      const double a = 2 * kPi * u(rng);
      add({pole.x() + 0.1 * std::cos(a), pole.y() + 0.1 * std::sin(a), 3 * u(rng)});
    }
  return c;
}

Eigen::Isometry3d make_T(double x, double y, double z, double yaw_rad) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(x, y, z);
  return T;
}

TEST(NdtGrid, CellStatisticsMatchHandComputedValues) {
  PointCloud c;
  // Six points in cell (0,0,0) at resolution 1, one NaN and one lone point elsewhere (dropped).
  const double pts[6][3] = {{0.1, 0.2, 0.3}, {0.5, 0.2, 0.3}, {0.1, 0.6, 0.3},
                            {0.1, 0.2, 0.7}, {0.5, 0.6, 0.7}, {0.3, 0.4, 0.5}};
  for (const auto& p : pts) c.points.emplace_back(static_cast<float>(p[0]), static_cast<float>(p[1]), static_cast<float>(p[2]));
  const float nan = std::numeric_limits<float>::quiet_NaN();
  c.points.emplace_back(nan, 0.f, 0.f);
  c.points.emplace_back(5.5f, 5.5f, 5.5f);
  NdtGridOptions o;
  o.resolution_m = 1.0;
  o.min_points_per_cell = 5;
  const NdtGrid grid(c, o);
  EXPECT_EQ(grid.finite_points(), 7u);
  ASSERT_EQ(grid.size(), 1u);
  const NdtCell* cell = grid.find(Eigen::Vector3i(0, 0, 0));
  ASSERT_NE(cell, nullptr);
  EXPECT_EQ(cell->count, 6u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : pts) mean += Eigen::Vector3d(p[0], p[1], p[2]);
  mean /= 6.0;
  Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
  for (const auto& p : pts) {
    const Eigen::Vector3d d = Eigen::Vector3d(p[0], p[1], p[2]) - mean;
    cov += d * d.transpose();
  }
  cov /= 5.0;
  // float storage of the points limits agreement to ~1e-7 relative
  EXPECT_LT((cell->mean - mean).norm(), 1e-7);
  EXPECT_LT((cell->sample_covariance - cov).norm(), 1e-7);
  // This covariance is well conditioned (eigenvalue ratio > 0.01), so regularisation leaves it.
  EXPECT_LT((cell->covariance - cov).norm(), 1e-7);
  EXPECT_EQ(grid.find(Eigen::Vector3i(5, 5, 5)), nullptr);
}

TEST(NdtGrid, DegenerateCellIsRegularisedToEigenvalueFloor) {
  PointCloud c;  // a planar patch z = 0.5: the z eigenvalue is 0 before regularisation
  for (int i = 0; i < 10; ++i)
    for (int j = 0; j < 10; ++j) c.points.emplace_back(0.05f + 0.1f * static_cast<float>(i), 0.05f + 0.1f * static_cast<float>(j), 0.5f);
  const NdtGrid grid(c, NdtGridOptions{});
  ASSERT_EQ(grid.size(), 1u);
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(grid.cells()[0].covariance);
  EXPECT_NEAR(es.eigenvalues()[0], 0.01 * es.eigenvalues()[2], 1e-9);
}

TEST(D2D, RecoversKnownTransformOnStructuredScene) {
  const Eigen::Isometry3d T_true = make_T(0.5, 0.0, 0.0, 5.0 * kPi / 180.0);
  const PointCloud target = structured_scene(1);
  // An independent sampling of the same scene from the source pose, expressed in the source frame.
  const PointCloud source = transformed(structured_scene(2), T_true.inverse());
  const RegistrationResult r = register_d2d(source, target, Eigen::Isometry3d::Identity(), RegistrationOptions{});
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(translation_error(r.T_target_source, T_true), 0.01);
  EXPECT_LT(rotation_error_deg(r.T_target_source, T_true), 0.1);
  EXPECT_GT(r.score, 0.0) << r.message << " it " << r.iterations << " t " << r.T_target_source.translation().transpose();
  EXPECT_TRUE(r.covariance.allFinite());
}

TEST(D2D, LooseCoarseTolerancesKeepTheFinalAnswer) {
  const Eigen::Isometry3d T_true = make_T(0.5, 0.0, 0.0, 5.0 * kPi / 180.0);
  const PointCloud target = structured_scene(1);
  const PointCloud source = transformed(structured_scene(2), T_true.inverse());
  RegistrationOptions strict;
  strict.coarse_tolerance_factor = 1.0;
  const RegistrationResult a = register_d2d(source, target, Eigen::Isometry3d::Identity(), strict);
  const RegistrationResult b = register_d2d(source, target, Eigen::Isometry3d::Identity(), RegistrationOptions{});
  EXPECT_TRUE(a.converged) << a.message;
  EXPECT_TRUE(b.converged) << b.message;
  EXPECT_LE(b.iterations, a.iterations);
  EXPECT_LT(translation_error(a.T_target_source, b.T_target_source), 1e-3);
  EXPECT_LT(rotation_error_deg(a.T_target_source, b.T_target_source), 0.01);
}

TEST(D2D, PlanarModeOnLaserLikeScan) {
  // A 2D "laser" scan of a room with pillars, z = 0.
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  PointCloud target;
  auto seg = [&](Eigen::Vector2d a, Eigen::Vector2d b, int n) {
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector2d p = a + (b - a) * u(rng);
      target.points.emplace_back(static_cast<float>(p.x()), static_cast<float>(p.y()), 0.f);
    }
  };
  seg({-10, -6}, {10, -6}, 4000);
  seg({10, -6}, {10, 6}, 2500);
  seg({10, 6}, {-10, 6}, 4000);
  seg({-10, 6}, {-10, -6}, 2500);
  seg({-3, -1}, {2, -1}, 1000);
  seg({2, -1}, {2, 3}, 800);
  seg({5, 1}, {7, 4}, 800);
  const Eigen::Isometry3d T_true = make_T(0.4, -0.3, 0.0, 4.0 * kPi / 180.0);
  const PointCloud source = transformed(target, T_true.inverse());
  RegistrationOptions o;
  o.planar = true;
  const RegistrationResult r = register_d2d(source, target, Eigen::Isometry3d::Identity(), o);
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LT(translation_error(r.T_target_source, T_true), 0.01);
  EXPECT_LT(rotation_error_deg(r.T_target_source, T_true), 0.1);
  EXPECT_EQ(r.T_target_source.translation().z(), 0.0);  // z is not estimated in planar mode
  EXPECT_EQ(r.covariance(2, 2), 0.0);
}

// Corridor along x: floor, ceiling and two walls on a regular 0.1 m lattice, so x is unobservable.
PointCloud corridor() {
  PointCloud c;
  for (int i = -200; i <= 200; ++i) {
    const float x = 0.1f * static_cast<float>(i);
    for (int j = 0; j <= 30; ++j) {
      const float z = 0.1f * static_cast<float>(j);
      c.points.emplace_back(x, -1.5f, z);
      c.points.emplace_back(x, 1.5f, z);
    }
    for (int j = -15; j <= 15; ++j) {
      const float y = 0.1f * static_cast<float>(j);
      c.points.emplace_back(x, y, 0.f);
      c.points.emplace_back(x, y, 3.f);
    }
  }
  return c;
}

TEST(D2D, PriorFixesTheUnobservableDirectionOfACorridor) {
  const PointCloud target = corridor();
  const Eigen::Isometry3d T_true = make_T(0.3, 0.2, 0.0, 0.0);
  const PointCloud source = transformed(target, T_true.inverse());
  RegistrationOptions o;
  // Without a prior: y is found, x stays about where it started (only the corridor ends inform it).
  const RegistrationResult free = register_d2d(source, target, Eigen::Isometry3d::Identity(), o);
  EXPECT_NEAR(free.T_target_source.translation().y(), 0.2, 0.01);
  // x less certain than y. D2D's Gaussian cells also penalise in-plane shifts, so the contrast
  // shrinks as the eigenvalue clamp thickens the walls (variance ratio 17 at
  // min_eigenvalue_ratio 0.01, 3.7 at the default 0.05).
  EXPECT_GT(free.covariance(0, 0), 3.0 * free.covariance(1, 1));
  // With a prior that is confident in x only: x follows the prior, y still follows the data.
  RegistrationPrior prior;
  prior.T_target_source = make_T(0.8, 0.0, 0.0, 0.0);
  prior.covariance = Covariance6::Identity() * 100.0;
  prior.covariance(0, 0) = 1e-6;  // 1 mm
  const RegistrationResult with = register_d2d(source, target, Eigen::Isometry3d::Identity(), o, prior);
  EXPECT_NEAR(with.T_target_source.translation().x(), 0.8, 0.01) << with.message << " it " << with.iterations << " free x " << free.T_target_source.translation().x() << " " << free.message;
  EXPECT_NEAR(with.T_target_source.translation().y(), 0.2, 0.01);
}

TEST(D2D, PrebuiltGridsGiveTheSameResultAsClouds) {
  const Eigen::Isometry3d T_true = make_T(0.5, 0.0, 0.0, 5.0 * kPi / 180.0);
  const PointCloud target = structured_scene(1);
  const PointCloud source = transformed(structured_scene(2), T_true.inverse());
  const RegistrationOptions o;
  std::vector<NdtGrid> sg, tg;
  for (double r : o.resolutions_m) {
    sg.emplace_back(source, grid_options_for(o, r));
    tg.emplace_back(target, grid_options_for(o, r));
  }
  const RegistrationResult a = register_d2d(source, target, Eigen::Isometry3d::Identity(), o);
  const RegistrationResult b = register_d2d(sg, tg, Eigen::Isometry3d::Identity(), o);
  EXPECT_TRUE(b.converged) << b.message;
  EXPECT_TRUE(a.T_target_source.isApprox(b.T_target_source, 1e-12));
  EXPECT_EQ(a.iterations, b.iterations);
  // Grids whose resolutions do not pair up are refused with a message.
  std::vector<NdtGrid> wrong(tg.rbegin(), tg.rend());
  const RegistrationResult c = register_d2d(sg, wrong, Eigen::Isometry3d::Identity(), o);
  EXPECT_FALSE(c.converged);
  EXPECT_NE(c.message.find("resolution"), std::string::npos);
}

TEST(D2D, EmptyOrNaNInputDoesNotConverge) {
  const PointCloud scene = structured_scene(2);
  PointCloud empty;
  PointCloud nans;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (int i = 0; i < 100; ++i) nans.points.emplace_back(nan, nan, nan);
  for (const auto* bad : {&empty, &nans}) {
    const RegistrationResult a = register_d2d(*bad, scene, Eigen::Isometry3d::Identity(), RegistrationOptions{});
    EXPECT_FALSE(a.converged);
    EXPECT_FALSE(a.message.empty());
    const RegistrationResult b = register_d2d(scene, *bad, Eigen::Isometry3d::Identity(), RegistrationOptions{});
    EXPECT_FALSE(b.converged);
    EXPECT_FALSE(b.message.empty());
  }
  // Clouds that do not overlap at all.
  const RegistrationResult far = register_d2d(scene, scene, make_T(1000, 0, 0, 0), RegistrationOptions{});
  EXPECT_FALSE(far.converged);
}

TEST(D2D, OptionsValidateNameTheField) {
  RegistrationOptions o;
  EXPECT_FALSE(o.Validate().has_value());
  o.resolutions_m = {1.0, -0.5};
  ASSERT_TRUE(o.Validate().has_value());
  EXPECT_EQ(o.Validate()->field, "resolutions_m");
  o = RegistrationOptions{};
  o.max_iterations = 0;
  EXPECT_EQ(o.Validate()->field, "max_iterations");
  o = RegistrationOptions{};
  o.neighbours = 9;
  EXPECT_EQ(o.Validate()->field, "neighbours");
  o = RegistrationOptions{};
  o.coarse_tolerance_factor = 0.5;
  EXPECT_EQ(o.Validate()->field, "coarse_tolerance_factor");
  o.coarse_tolerance_factor = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(o.Validate()->field, "coarse_tolerance_factor");
  o = RegistrationOptions{};
  o.translation_tolerance_m = 0.0;
  EXPECT_EQ(o.Validate()->field, "translation_tolerance_m");
  const RegistrationResult r = register_d2d(structured_scene(4), structured_scene(4), Eigen::Isometry3d::Identity(), o);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.message.find("translation_tolerance_m"), std::string::npos);
  NdtGridOptions g;
  g.resolution_m = 0.0;
  EXPECT_EQ(g.Validate()->field, "resolution_m");
  EXPECT_THROW(NdtGrid(PointCloud{}, g), std::invalid_argument);
}

TEST(D2DRealData, VelodynePairMatchesSmallGicpReference) {
  const std::filesystem::path dir = std::filesystem::path(SEMMAP_SOURCE_DIR) / ".." / "shared" / "data" / "scans" / "velodyne_pair";
  if (!std::filesystem::exists(dir / "source.pcd")) GTEST_SKIP() << "real data absent: " << dir.string() << " not found";
  const PointCloud source = read_pcd((dir / "source.pcd").string());
  const PointCloud target = read_pcd((dir / "target.pcd").string());
  std::ifstream in(dir / "T_target_source.small_gicp.txt");
  Eigen::Matrix4d m;
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) in >> m(i, j);
  ASSERT_TRUE(in) << "cannot read the reference transform";
  Eigen::Isometry3d T_ref(m);
  const RegistrationResult r = register_d2d(source, target, Eigen::Isometry3d::Identity(), RegistrationOptions{});
  EXPECT_TRUE(r.converged) << r.message;
  EXPECT_LE(translation_error(r.T_target_source, T_ref), 0.05);
  EXPECT_LE(rotation_error_deg(r.T_target_source, T_ref), 0.5);
  // The same minimum from initial guesses 0.5 m / 5 deg away from the reference.
  const Eigen::Isometry3d offsets[] = {make_T(0.5, 0.0, 0.0, 0.0), make_T(-0.3, 0.4, 0.0, 0.0),
                                       make_T(0.0, 0.0, 0.0, 5.0 * kPi / 180.0), make_T(0.3, -0.3, 0.1, -5.0 * kPi / 180.0)};
  for (const Eigen::Isometry3d& offset : offsets) {
    const RegistrationResult o = register_d2d(source, target, T_ref * offset, RegistrationOptions{});
    EXPECT_TRUE(o.converged) << o.message;
    EXPECT_LE(translation_error(o.T_target_source, r.T_target_source), 0.002);
    EXPECT_LE(rotation_error_deg(o.T_target_source, r.T_target_source), 0.02);
  }
}

}  // namespace
}  // namespace semmap
