#include <gtest/gtest.h>

#include "semmap/sim/people.hpp"

namespace semmap::sim {
namespace {

PeopleOptions one_corridor(int count) {
  PeopleOptions options;
  options.count = count;
  options.speed_mps = 1.0;
  options.speed_spread_mps = 0.0;
  options.flows.push_back({{{0, 0}, {10, 0}}, 1.0});
  return options;
}

TEST(People, WalkersStayOnTheirFlowAndGoThereAndBack) {
  const PeopleSimulator people(one_corridor(5), 1);
  for (double t = 0; t < 40; t += 0.7) {
    for (const PersonState& p : people.at(t)) {
      ASSERT_NEAR(p.position_m.y(), 0.0, 1e-9);
      ASSERT_GE(p.position_m.x(), -1e-9);
      ASSERT_LE(p.position_m.x(), 10 + 1e-9);
      ASSERT_NEAR(p.velocity_mps.norm(), 1.0, 1e-9);
    }
  }
  // After exactly one round trip (20 m at 1 m/s) everyone is back where they started.
  const auto start = people.at(0), later = people.at(20);
  for (std::size_t i = 0; i < start.size(); ++i) EXPECT_NEAR((start[i].position_m - later[i].position_m).norm(), 0.0, 1e-9);
}

TEST(People, DetectorSeesWhoIsInRangeAndInSightOnly) {
  std::vector<PersonState> people = {{0, {3, 0}, {1, 0}}, {1, {30, 0}, {1, 0}}, {2, {0, 5}, {1, 0}}};
  Box wall;
  wall.center_m = {0, 2.5, 2};
  wall.half_size_m = {3, 0.1, 2};
  wall.label = SurfaceLabel::kWall;
  const Raycaster raycaster({wall});
  DetectorOptions options;
  options.miss_probability = 0;
  options.position_noise_m = 0;
  options.false_positives_per_scan = 0;
  std::mt19937 rng(1);
  const auto detections = detect_people(people, raycaster, {0, 0, 1.2}, options, rng);
  ASSERT_EQ(detections.size(), 1u);  // person 1 is out of range, person 2 is behind the wall
  EXPECT_EQ(detections[0].person_id, 0);
  EXPECT_EQ(detections[0].position_m, Eigen::Vector2d(3, 0));
  // With misses at 50 %, about half of 2000 tries see the person.
  options.miss_probability = 0.5;
  int seen = 0;
  for (int i = 0; i < 2000; ++i) seen += static_cast<int>(detect_people({people[0]}, raycaster, {0, 0, 1.2}, options, rng).size());
  EXPECT_NEAR(seen, 1000, 100);  // 4.5 standard deviations
}

}  // namespace
}  // namespace semmap::sim
