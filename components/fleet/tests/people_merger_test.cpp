#include <gtest/gtest.h>

#include "semmap/fleet/people_merger.hpp"

namespace semmap::fleet {
namespace {

constexpr std::int64_t kMs = 1'000'000;

PersonDetection2D at(double x, double y, double confidence = 0.9) { return {Eigen::Vector2d(x, y), confidence}; }

TEST(PeopleMerger, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_FALSE(PeopleMergeOptions{}.Validate());
  PeopleMergeOptions o;
  o.silence_s = -1;
  EXPECT_EQ(o.Validate()->field, "silence_s");
  EXPECT_THROW(PeopleMerger{o}, std::invalid_argument);
}

TEST(PeopleMerger, AScanWaitsUntilEveryRobotCaughtUpThenOneScanPerStampInOrder) {
  PeopleMerger merger(PeopleMergeOptions{});  // 2 s of silence releases
  merger.add("robot1", 1000 * kMs, {at(0, 0)}, 10.0);
  merger.add("robot1", 1100 * kMs, {at(1, 0)}, 10.1);
  EXPECT_EQ(merger.take_ready(10.1).size(), 2u) << "one robot: nothing to wait for";
  merger.add("robot2", 1000 * kMs, {at(5, 5)}, 10.2);
  EXPECT_EQ(merger.dropped_late(), 1u) << "robot2's 1.0 s came after 1.1 s went out";

  PeopleMerger two(PeopleMergeOptions{});
  two.add("robot1", 1000 * kMs, {at(0, 0)}, 10.0);
  two.add("robot2", 900 * kMs, {}, 10.0);
  two.add("robot1", 1100 * kMs, {at(1, 0)}, 10.1);
  two.add("robot1", 1200 * kMs, {at(2, 0)}, 10.2);
  std::vector<PeopleScan> ready = two.take_ready(10.2);
  ASSERT_EQ(ready.size(), 1u) << "robot2 (far behind: its odometry is slower) holds 1.0 s and later back";
  EXPECT_EQ(ready[0].stamp_ns, 900 * kMs);
  two.add("robot2", 1000 * kMs, {at(5, 5)}, 10.3);
  ready = two.take_ready(10.3);
  ASSERT_EQ(ready.size(), 1u);
  EXPECT_EQ(ready[0].stamp_ns, 1000 * kMs);
  EXPECT_EQ(ready[0].detections.size(), 2u) << "both robots' detections of 1.0 s in one scan";
  // robot2 falls silent: after silence_s it no longer holds robot1's scans back.
  EXPECT_TRUE(two.take_ready(11.0).empty());
  ready = two.take_ready(12.5);
  ASSERT_EQ(ready.size(), 2u);
  EXPECT_EQ(ready[1].stamp_ns, 1200 * kMs);
  EXPECT_EQ(two.dropped_late(), 0u);
  two.add("robot1", 1300 * kMs, {}, 12.6);
  EXPECT_EQ(two.flush().size(), 1u);
}

TEST(PeopleMerger, OnePersonSeenByTwoRobotsIsOneDetection) {
  PeopleMerger merger(PeopleMergeOptions{});
  merger.add("robot1", 1000 * kMs, {at(2.0, 3.0, 0.5), at(8, 8, 0.7)}, 0.0);
  merger.add("robot2", 1000 * kMs, {at(2.1, 3.0, 0.9)}, 0.0);
  const std::vector<PeopleScan> scans = merger.take_ready(0.0);
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].detections.size(), 2u);
  // The more confident of the two 0.1 m apart is kept; most confident first.
  EXPECT_DOUBLE_EQ(scans[0].detections[0].position_m.x(), 2.1);
  EXPECT_DOUBLE_EQ(scans[0].detections[0].confidence, 0.9);
  EXPECT_DOUBLE_EQ(scans[0].detections[1].position_m.x(), 8.0);
}

}  // namespace
}  // namespace semmap::fleet
