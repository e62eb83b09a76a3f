#include "semmap/flow/track_detections.hpp"

#include <cmath>
#include <set>
#include <stdexcept>

#include <gtest/gtest.h>

namespace semmap::flow {
namespace {

// Two robots' detectors at 10 Hz, each seeing one walker: robot1's walks +x at 1 m/s, robot2's -y
// at 0.5 m/s. The rows are interleaved by robot, as a fleet log is.
std::vector<PersonDetection> two_detectors() {
  std::vector<PersonDetection> rows;
  for (int k = 0; k < 40; ++k) {
    const double t = 0.1 * k;
    rows.push_back({t, "robot1", 1.0 * t, 2.0});
    rows.push_back({t, "robot2", 5.0, 10.0 - 0.5 * t});
  }
  return rows;
}

TEST(TrackDetections, EachRobotsDetectionsAreTrackedIntoSpeedAndHeading) {
  const TrackedDetections tracked = track_detections(two_detectors());
  EXPECT_EQ(tracked.robots, 2u);
  EXPECT_EQ(tracked.rows_reordered, 0u);
  EXPECT_EQ(tracked.stats.scans, 80u);
  EXPECT_EQ(tracked.stats.detections, 80u);
  EXPECT_EQ(tracked.stats.tracks_started, 2u);
  ASSERT_FALSE(tracked.observations.empty());
  std::set<std::int64_t> ids;
  for (const PersonObservation& o : tracked.observations) {
    ids.insert(o.person_id);
    if (o.x_m < 4.5) {  // robot1's walker
      EXPECT_NEAR(o.speed_mps, 1.0, 1e-6);
      EXPECT_NEAR(o.heading_rad, 0.0, 1e-6);
    } else {
      EXPECT_NEAR(o.speed_mps, 0.5, 1e-6);
      EXPECT_NEAR(o.heading_rad, -M_PI / 2, 1e-6);
    }
  }
  EXPECT_EQ(ids.size(), 2u);  // one track per robot, ids apart
  EXPECT_EQ(tracked.observations.size(), tracked.stats.observations);
}

TEST(TrackDetections, RowsOutOfOrderAreSortedAndCounted) {
  std::vector<PersonDetection> rows = two_detectors();
  std::swap(rows[10], rows[12]);  // robot1's scans 5 and 6 swapped
  const TrackedDetections tracked = track_detections(rows);
  EXPECT_EQ(tracked.rows_reordered, 1u);
  EXPECT_EQ(tracked.stats.scans_out_of_order, 0u);
  EXPECT_EQ(tracked.observations.size(), track_detections(two_detectors()).observations.size());
}

TEST(TrackDetections, BadTrackerOptionsAreRefusedEvenWithoutDetections) {
  TrackerOptions options;
  options.gate_m = -1;
  EXPECT_THROW(track_detections({}, options), std::invalid_argument);
  EXPECT_THROW(track_detections(two_detectors(), options), std::invalid_argument);
}

}  // namespace
}  // namespace semmap::flow
