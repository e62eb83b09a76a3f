#include <gtest/gtest.h>

#include "semmap/fleet/people_merger.hpp"

namespace semmap::fleet {
namespace {

constexpr std::int64_t kMs = 1'000'000;

PersonDetection2D at(double x, double y, double confidence = 0.9) { return {Eigen::Vector2d(x, y), confidence}; }

TEST(PeopleMerger, DefaultsValidateAndBadValuesAreNamed) {
  EXPECT_FALSE(PeopleMergeOptions{}.Validate());
  PeopleMergeOptions o;
  o.reorder_window_s = -1;
  EXPECT_EQ(o.Validate()->field, "reorder_window_s");
  EXPECT_THROW(PeopleMerger{o}, std::invalid_argument);
}

TEST(PeopleMerger, OneScanPerStampInOrderAfterTheWindow) {
  PeopleMergeOptions options;
  options.reorder_window_s = 0.3;
  PeopleMerger merger(options);
  merger.add(1000 * kMs, {at(0, 0)});   // robot1 at 1.0 s
  merger.add(1100 * kMs, {at(1, 0)});   // robot1 at 1.1 s
  merger.add(1000 * kMs, {at(5, 5)});   // robot2 at 1.0 s, arriving later
  EXPECT_TRUE(merger.take_ready().empty()) << "the newest is 1.1 s: nothing is 0.3 s older yet";
  merger.add(1300 * kMs, {});
  const std::vector<PeopleScan> ready = merger.take_ready();
  ASSERT_EQ(ready.size(), 1u) << "1.0 s is 0.3 s before 1.3 s; 1.1 s is not";
  EXPECT_EQ(ready[0].stamp_ns, 1000 * kMs);
  EXPECT_EQ(ready[0].detections.size(), 2u) << "both robots' detections of 1.0 s in one scan";
  merger.add(900 * kMs, {at(0, 0)});
  EXPECT_EQ(merger.dropped_late(), 1u) << "older than a scan already sent";
  const std::vector<PeopleScan> rest = merger.flush();
  ASSERT_EQ(rest.size(), 2u);
  EXPECT_EQ(rest[0].stamp_ns, 1100 * kMs);
  EXPECT_EQ(rest[1].stamp_ns, 1300 * kMs);
}

TEST(PeopleMerger, OnePersonSeenByTwoRobotsIsOneDetection) {
  PeopleMerger merger(PeopleMergeOptions{});
  merger.add(1000 * kMs, {at(2.0, 3.0, 0.5), at(8, 8, 0.7)});
  merger.add(1000 * kMs, {at(2.1, 3.0, 0.9)});
  const std::vector<PeopleScan> scans = merger.flush();
  ASSERT_EQ(scans.size(), 1u);
  ASSERT_EQ(scans[0].detections.size(), 2u);
  // The more confident of the two 0.1 m apart is kept; most confident first.
  EXPECT_DOUBLE_EQ(scans[0].detections[0].position_m.x(), 2.1);
  EXPECT_DOUBLE_EQ(scans[0].detections[0].confidence, 0.9);
  EXPECT_DOUBLE_EQ(scans[0].detections[1].position_m.x(), 8.0);
}

}  // namespace
}  // namespace semmap::fleet
