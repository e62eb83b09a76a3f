#include "semmap/core/synthetic_scans.hpp"

#include <gtest/gtest.h>

namespace semmap {
namespace {

TEST(SyntheticScans, DefaultsAreValid) { EXPECT_FALSE(SyntheticScanOptions{}.Validate().has_value()); }

TEST(SyntheticScans, InvalidOptionsNameTheField) {
  SyntheticScanOptions options;
  options.scan_rate_hz = 0;
  ASSERT_TRUE(options.Validate().has_value());
  EXPECT_EQ(options.Validate()->field, "scan_rate_hz");
  options = {};
  options.scan_count = 1000;
  EXPECT_EQ(options.Validate()->field, "scan_count");
}

TEST(SyntheticScans, PointsLieOnTheRoomSurfaces) {
  SyntheticScanOptions options;
  options.scan_count = 3;
  const SyntheticSequence sequence = make_synthetic_sequence(options);
  ASSERT_EQ(sequence.scans.size(), 3u);
  ASSERT_EQ(sequence.T_map_sensor.size(), 3u);
  for (std::size_t s = 0; s < sequence.scans.size(); ++s) {
    const PointCloud& scan = sequence.scans[s];
    EXPECT_EQ(scan.seq, s);
    EXPECT_EQ(scan.stamp_ns, sequence.T_map_sensor[s].stamp_ns);
    EXPECT_GT(scan.size(), 10000u);
    for (const Eigen::Vector3f& p : scan.points) {
      const Eigen::Vector3d q = sequence.T_map_sensor[s].T_frame_body * p.cast<double>();
      // Every hit is inside the room's bounds (floor at z = 0, walls at the room's edges).
      ASSERT_GE(q.x(), -1e-3);
      ASSERT_LE(q.x(), options.room_length_m + 1e-3);
      ASSERT_GE(q.y(), -1e-3);
      ASSERT_LE(q.y(), options.room_width_m + 1e-3);
      ASSERT_GE(q.z(), -1e-3);
      ASSERT_LE(q.z(), options.wall_height_m + 1e-3);
    }
  }
}

}  // namespace
}  // namespace semmap
