// CLiFF-maps of synthetic flows with known directions and shares, of bad input, and of THÖR1.
#include "semmap/flow/build_cliff_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <random>

#include "flow_test_data.hpp"
#include "semmap/flow/semi_wrapped_mixture.hpp"

namespace semmap::flow {
namespace {

using testing::add_stream;
using testing::angle_between;
using testing::deg;
using testing::Stream;

// The component nearest in heading to heading_rad, or nullptr.
const CliffComponent* nearest(const CliffLocation& l, double heading_rad) {
  const CliffComponent* best = nullptr;
  for (const CliffComponent& c : l.components) {
    if (best == nullptr || angle_between(c.heading_rad, heading_rad) < angle_between(best->heading_rad, heading_rad)) best = &c;
  }
  return best;
}

// The weight of the components within 20 deg of heading_rad (a flow's heading noise is 5 deg).
double weight_near(const CliffLocation& l, double heading_rad) {
  double w = 0.0;
  for (const CliffComponent& c : l.components) w += angle_between(c.heading_rad, heading_rad) < 20.0 * M_PI / 180.0 ? c.weight : 0.0;
  return w;
}

// Locations at least `margin` inside the rectangle (their radius sees only the stream).
std::vector<const CliffLocation*> inside(const CliffMap& map, double min_x, double max_x, double min_y, double max_y, double margin) {
  std::vector<const CliffLocation*> out;
  for (const CliffLocation& l : map.locations) {
    const Eigen::Vector2d& p = l.position_m;
    if (p.x() >= min_x + margin && p.x() <= max_x - margin && p.y() >= min_y + margin && p.y() <= max_y - margin) out.push_back(&l);
  }
  return out;
}

TEST(CliffOptions, DefaultsAreValidAndBadValuesNamed) {
  EXPECT_FALSE(CliffOptions{}.Validate());
  CliffOptions o;
  o.grid_m = 0.0;
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "grid_m");
  o = {};
  o.bandwidth_heading_rad = 0.1;  // the speed bandwidth left automatic: ambiguous
  ASSERT_TRUE(o.Validate());
  EXPECT_EQ(o.Validate()->field, "bandwidth_speed_mps");
  o = {};
  o.min_observations = 1;
  EXPECT_EQ(o.Validate()->field, "min_observations");
  EXPECT_THROW(build_cliff_map({}, o), std::invalid_argument);
}

// Everybody walks +x along a 10 x 2 m corridor at 1.2 m/s: one direction everywhere.
TEST(BuildCliffMap, OneWayCorridor) {
  std::mt19937 rng(1);
  std::vector<PersonObservation> people;
  add_stream(people, {0, 10, 0, 2, 0.0, 1.2, 4000}, rng);
  const CliffBuild b = build_cliff_map(people, CliffOptions{});
  EXPECT_EQ(b.observations_used, 4000u);
  EXPECT_EQ(b.observations_moving, 4000u);
  const auto cells = inside(b.map, 0, 10, 0, 2, 0.5);
  ASSERT_GE(cells.size(), 15u);  // 0.5 m lattice, 1 m in from each side: 19 x 3 nodes
  double max_p = 0.0;
  for (const CliffLocation& l : b.map.locations) max_p = std::max(max_p, l.p);
  EXPECT_DOUBLE_EQ(max_p, 1.0);  // p is relative to the busiest location
  for (const CliffLocation* l : cells) {
    const CliffComponent* s = l->strongest();
    ASSERT_NE(s, nullptr) << l->position_m.transpose();
    // ~60 samples of sd 4.6 deg: the mean is within ~1.5 deg (3 standard errors of 0.6 deg plus
    // the mixture's pull); 3 deg leaves room.
    EXPECT_LT(deg(angle_between(s->heading_rad, 0.0)), 3.0) << l->position_m.transpose();
    EXPECT_NEAR(s->speed_mps, 1.2, 0.05);
    // A finite sample can look like two close bumps (EM then keeps both): the weight in the
    // flow's direction is what must be whole.
    EXPECT_GT(weight_near(*l, 0.0), 0.99) << l->position_m.transpose();
    EXPECT_DOUBLE_EQ(l->q, 1.0);
    EXPECT_GT(l->p, 0.5);       // uniform density: inner cells within sampling noise of the busiest
  }
}

// 70 % walk +x, 30 % walk -x: two components with those weights.
TEST(BuildCliffMap, TwoWayCorridorSharesTheWeights) {
  std::mt19937 rng(2);
  std::vector<PersonObservation> people;
  add_stream(people, {0, 10, 0, 2, 0.0, 1.2, 5600}, rng);
  add_stream(people, {0, 10, 0, 2, M_PI, 1.0, 2400}, rng, 1000);
  const CliffBuild b = build_cliff_map(people, CliffOptions{});
  const auto cells = inside(b.map, 0, 10, 0, 2, 0.5);
  ASSERT_GE(cells.size(), 15u);
  for (const CliffLocation* l : cells) {
    ASSERT_GE(l->components.size(), 2u) << l->position_m.transpose();
    const CliffComponent* east = nearest(*l, 0.0);
    const CliffComponent* west = nearest(*l, M_PI);
    ASSERT_NE(east, west);
    EXPECT_LT(deg(angle_between(east->heading_rad, 0.0)), 3.0);
    EXPECT_LT(deg(angle_between(west->heading_rad, M_PI)), 4.0);  // fewer samples
    // ~120 samples per location: the binomial share's sd is 0.04; 0.12 is 3 of them.
    EXPECT_NEAR(weight_near(*l, 0.0), 0.7, 0.12) << l->position_m.transpose();
    EXPECT_NEAR(weight_near(*l, M_PI), 0.3, 0.12) << l->position_m.transpose();
    EXPECT_NEAR(east->speed_mps, 1.2, 0.06);
    EXPECT_NEAR(west->speed_mps, 1.0, 0.08);
  }
}

// Heading near pi: half the samples read ~+pi, half ~-pi. One component at pi, not two.
TEST(BuildCliffMap, HeadingAcrossPiIsOneFlow) {
  std::mt19937 rng(3);
  std::vector<PersonObservation> people;
  add_stream(people, {0, 6, 0, 2, M_PI - 0.02, 1.1, 2400}, rng);
  std::size_t negative = 0;
  for (const auto& o : people) negative += o.heading_rad < 0.0;
  ASSERT_GT(negative, 600u);  // the wrap really is in the data
  const CliffBuild b = build_cliff_map(people, CliffOptions{});
  const auto cells = inside(b.map, 0, 6, 0, 2, 0.5);
  ASSERT_GE(cells.size(), 5u);
  for (const CliffLocation* l : cells) {
    const CliffComponent* s = l->strongest();
    ASSERT_NE(s, nullptr);
    EXPECT_LT(deg(angle_between(s->heading_rad, M_PI - 0.02)), 3.0);
    EXPECT_GE(s->heading_rad, 0.0);
    EXPECT_LT(s->heading_rad, 2.0 * M_PI);
    EXPECT_GT(weight_near(*l, M_PI), 0.99) << l->position_m.transpose();
    EXPECT_LT(s->covariance(0, 0), 0.02);  // ~(0.08 rad)^2 = 0.0064, not a circle-wide spread
  }
}

// A +x corridor crossing a +y corridor: in the crossing, both directions, weighted by their
// densities (equal here); outside it, one.
TEST(BuildCliffMap, CrossingHasBothDirections) {
  std::mt19937 rng(4);
  std::vector<PersonObservation> people;
  add_stream(people, {0, 10, 4, 6, 0.0, 1.2, 4000}, rng);
  add_stream(people, {4, 6, 0, 10, M_PI / 2, 1.2, 4000}, rng, 1000);
  const CliffBuild b = build_cliff_map(people, CliffOptions{});
  const auto crossing = inside(b.map, 4, 6, 4, 6, 0.5);
  ASSERT_GE(crossing.size(), 4u);
  for (const CliffLocation* l : crossing) {
    const CliffComponent* east = nearest(*l, 0.0);
    const CliffComponent* north = nearest(*l, M_PI / 2);
    ASSERT_NE(east, north) << l->position_m.transpose();
    EXPECT_LT(deg(angle_between(east->heading_rad, 0.0)), 3.0);
    EXPECT_LT(deg(angle_between(north->heading_rad, M_PI / 2)), 3.0);
    EXPECT_NEAR(weight_near(*l, 0.0), 0.5, 0.12);
    EXPECT_NEAR(weight_near(*l, M_PI / 2), 0.5, 0.12);
    EXPECT_DOUBLE_EQ(l->p, 1.0 * l->observations / std::max_element(b.map.locations.begin(), b.map.locations.end(),
        [](const CliffLocation& a, const CliffLocation& c) { return a.observations < c.observations; })->observations);
  }
  // The crossing sees both streams: about twice the observations of a corridor cell.
  const auto west_arm = inside(b.map, 0, 3.5, 4, 6, 0.5);
  ASSERT_FALSE(west_arm.empty());
  double crossing_p = 0.0, arm_p = 0.0;
  for (const auto* l : crossing) crossing_p += l->p / crossing.size();
  for (const auto* l : west_arm) arm_p += l->p / west_arm.size();
  EXPECT_NEAR(crossing_p / arm_p, 2.0, 0.4);
  for (const CliffLocation* l : west_arm) EXPECT_LT(deg(angle_between(l->strongest()->heading_rad, 0.0)), 3.0);
}

// People standing still count for q, not for the directions.
TEST(BuildCliffMap, StandingPeopleLowerQOnly) {
  std::mt19937 rng(5);
  std::vector<PersonObservation> people;
  add_stream(people, {0, 6, 0, 2, 1.0, 1.2, 3000}, rng);
  std::uniform_real_distribution<double> ux(0, 6), uy(0, 2), uh(-M_PI, M_PI);
  for (int i = 0; i < 1000; ++i) {
    PersonObservation o;
    o.person_id = 5000 + i;
    o.x_m = ux(rng);
    o.y_m = uy(rng);
    o.speed_mps = 0.0;
    o.heading_rad = uh(rng);  // meaningless when still
    people.push_back(o);
  }
  const CliffBuild b = build_cliff_map(people, CliffOptions{});
  EXPECT_EQ(b.observations_moving, 3000u);
  const auto cells = inside(b.map, 0, 6, 0, 2, 0.5);
  ASSERT_GE(cells.size(), 5u);
  for (const CliffLocation* l : cells) {
    EXPECT_NEAR(l->q, 0.75, 0.1);  // ~60 observations per location: sd of the share 0.06
    EXPECT_LT(deg(angle_between(l->strongest()->heading_rad, 1.0)), 3.0);
    EXPECT_GT(weight_near(*l, 1.0), 0.99);
  }
}

TEST(BuildCliffMap, BadInputGivesNotesNotCrashes) {
  const CliffBuild none = build_cliff_map({}, CliffOptions{});
  EXPECT_TRUE(none.map.locations.empty());
  ASSERT_FALSE(none.notes.empty());
  EXPECT_NE(none.notes.back().find("no observations"), std::string::npos);

  PersonObservation one;
  one.x_m = 1;
  one.y_m = 2;
  one.speed_mps = 1;
  const CliffBuild single = build_cliff_map({one}, CliffOptions{});
  EXPECT_TRUE(single.map.locations.empty());
  ASSERT_FALSE(single.notes.empty());
  EXPECT_NE(single.notes.back().find("no location has 3 observations"), std::string::npos);

  // Three alike at one point: a location with one component at their heading and speed, its
  // spread the floor (a flow where everybody walks alike is still a flow).
  const CliffBuild same = build_cliff_map({one, one, one}, CliffOptions{});
  ASSERT_FALSE(same.map.locations.empty());
  for (const auto& l : same.map.locations) {
    ASSERT_EQ(l.components.size(), 1u);
    EXPECT_NEAR(l.components[0].weight, 1.0, 1e-12);
    EXPECT_NEAR(l.components[0].heading_rad, 0.0, 1e-9);
    EXPECT_NEAR(l.components[0].speed_mps, 1.0, 1e-9);
    EXPECT_NEAR(l.components[0].covariance(0, 0), 0.02 * 0.02, 1e-12);
    EXPECT_NEAR(l.components[0].covariance(1, 1), 0.02 * 0.02, 1e-12);
  }

  std::vector<PersonObservation> bad = {one, one, one};
  bad[0].x_m = std::nan("");
  bad[1].speed_mps = -1;
  bad[2].stamp_s = 5;
  PersonObservation earlier = one;
  earlier.stamp_s = 4;  // same person, back in time
  bad.push_back(earlier);
  const CliffBuild b = build_cliff_map(bad, CliffOptions{});
  EXPECT_EQ(b.observations_used, 2u);
  EXPECT_EQ(b.time_reversals, 1u);
  std::string all;
  for (const auto& n : b.notes) all += n + "\n";
  EXPECT_NE(all.find("1 observations with a non-finite value dropped"), std::string::npos) << all;
  EXPECT_NE(all.find("1 observations with a negative speed dropped"), std::string::npos) << all;
  EXPECT_NE(all.find("1 steps back in time"), std::string::npos) << all;

  PersonObservation far = one;
  far.x_m = 1e7;  // km taken for m: a lattice too large to be a site
  EXPECT_THROW(build_cliff_map({one, far}, CliffOptions{}), std::invalid_argument);
}

// THÖR1 beside its reference map (bench/flow_bench.cpp prints the figures): on the reference's
// lattice, semmap's strongest direction lies near one of the reference's major components.
TEST(BuildCliffMap, Thor1AgreesWithTheReferenceMap) {
  const std::string data = testing::shared_data_dir();
  if (data.empty()) GTEST_SKIP() << "../shared/data is absent: this test reads THÖR1's tracks and reference CLiFF-map";
  const auto people = read_thor_csv(data + "/pedestrians/thor1/tracks.csv");
  const CliffMap reference = read_cliff_csv(data + "/pedestrians/thor1/reference_cliff.csv");
  CliffOptions options;
  options.grid_origin_x_m = reference.locations.front().position_m.x();
  options.grid_origin_y_m = reference.locations.front().position_m.y();
  const CliffBuild b = build_cliff_map(people, options);
  std::vector<double> angles;
  for (const CliffLocation& l : b.map.locations) {
    if (l.strongest() == nullptr) continue;
    for (const CliffLocation& r : reference.locations) {
      if ((r.position_m - l.position_m).cwiseAbs().maxCoeff() > 0.25) continue;
      double nearest_major = M_PI;
      for (const CliffComponent& c : r.components) {
        if (c.weight >= 0.2) nearest_major = std::min(nearest_major, angle_between(c.heading_rad, l.strongest()->heading_rad));
      }
      angles.push_back(deg(nearest_major));
    }
  }
  ASSERT_GE(angles.size(), 250u);  // measured 277 of semmap's 286 locations with a mixture
  std::sort(angles.begin(), angles.end());
  const double within_30 = static_cast<double>(std::upper_bound(angles.begin(), angles.end(), 30.0) - angles.begin()) / angles.size();
  // Measured: median 14.5 deg, 65 % within 30 deg (a map of unrelated directions: median ~45 deg
  // to the nearest of ~2 components, ~1/3 within 30 deg).
  EXPECT_LT(angles[angles.size() / 2], 20.0);
  EXPECT_GT(within_30, 0.55);
}

TEST(SemiWrappedMixture, DensityWrapsAndIntegratesToOne) {
  const Eigen::Vector2d mean(0.05, 1.0);
  Eigen::Matrix2d cov;
  cov << 0.04, 0.0, 0.0, 0.01;
  // Just below 2 pi is 0.1 rad from the mean: the same density as 0.15.
  EXPECT_NEAR(semi_wrapped_density({2 * M_PI - 0.05, 1.0}, mean, cov, 1), semi_wrapped_density({0.15, 1.0}, mean, cov, 1), 1e-12);
  double integral = 0.0;
  const double dt = 2 * M_PI / 400, dr = 0.01;
  for (int i = 0; i < 400; ++i)
    for (int j = 0; j < 200; ++j) integral += semi_wrapped_density({(i + 0.5) * dt, (j + 0.5) * dr}, mean, cov, 1) * dt * dr;
  EXPECT_NEAR(integral, 1.0, 1e-3);
}

}  // namespace
}  // namespace semmap::flow

namespace semmap::flow {
namespace {

// Issue 18: 5000 rows at one spot took 120 s. Whatever their headings and speeds, one location's
// fit is bounded (docs/methods/flow.md, "Bounded work per location").
TEST(BuildCliffMap, FiveThousandObservationsAtOneSpotAreFittedQuickly) {
  std::mt19937 rng(18);
  std::uniform_real_distribution<double> heading(-M_PI, M_PI), speed(0.1, 2.0);
  for (const char* kind : {"alike", "spread"}) {
    SCOPED_TRACE(kind);
    std::vector<PersonObservation> rows(5000);
    for (std::size_t i = 0; i < rows.size(); ++i) {
      rows[i].stamp_s = 0.1 * static_cast<double>(i);
      rows[i].person_id = static_cast<std::int64_t>(i % 7);
      rows[i].x_m = 3.0;
      rows[i].y_m = 4.0;
      rows[i].speed_mps = kind[0] == 'a' ? 1.2 : speed(rng);
      rows[i].heading_rad = kind[0] == 'a' ? 0.5 : heading(rng);
    }
    const auto start = std::chrono::steady_clock::now();
    const CliffBuild build = build_cliff_map(rows, CliffOptions{});
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // 0.84 s in Release, 2.3 s under the sanitizers; before the sample cap it took 120-170 s.
    EXPECT_LT(seconds, 20.0);
    ASSERT_FALSE(build.map.locations.empty());
    std::printf("[ measured ] %s: %zu locations in %.3f s\n", kind, build.map.locations.size(), seconds);
  }
}

}  // namespace
}  // namespace semmap::flow
