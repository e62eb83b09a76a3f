// The Cyclone client's conversions of idlc-generated samples into semmap's types: values as the
// IDL defines them, and a peer's inconsistent sample refused with a message naming robot and cell.
#include "received_maps.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

namespace semmap::interop {
namespace {

// A 2 x 2 grid of robot "r7" rotated by yaw_rad about z, cells given (they stay owned by the test).
semmap_msg_OccupancyGrid grid_msg(std::vector<std::uint8_t>& cells, double yaw_rad) {
  semmap_msg_OccupancyGrid m{};
  m.robot_id = const_cast<char*>("r7");
  m.header.frame_id = const_cast<char*>("map");
  m.header.stamp_ns = 42;
  m.version = 3;
  m.resolution_m = 0.1;
  m.width = 2;
  m.height = 2;
  m.origin.position.x = 1.5;
  m.origin.position.y = -2.0;
  m.origin.orientation.z = std::sin(yaw_rad / 2);
  m.origin.orientation.w = std::cos(yaw_rad / 2);
  m.cells._buffer = cells.data();
  m.cells._length = static_cast<std::uint32_t>(cells.size());
  m.cells._maximum = m.cells._length;
  return m;
}

TEST(ReceivedMaps, GridCellsAndOriginAsTheIdlDefinesThem) {
  std::vector<std::uint8_t> cells = {0, 100, 255, 50};
  const OccupancyGrid grid = to_grid(grid_msg(cells, 0.3));
  EXPECT_EQ(grid.width, 2);
  EXPECT_EQ(grid.height, 2);
  EXPECT_EQ(grid.cells, (std::vector<std::int8_t>{0, 100, OccupancyGrid::kUnknown, 50}));
  EXPECT_EQ(grid.origin_x_m, 1.5);
  EXPECT_EQ(grid.origin_y_m, -2.0);
  EXPECT_NEAR(grid.origin_yaw_rad, 0.3, 1e-15);

  const nlohmann::json j = summary(grid_msg(cells, 0.3));
  EXPECT_EQ(j.at("robot_id"), "r7");
  EXPECT_EQ(j.at("version"), 3);
  EXPECT_EQ(j.at("cells_unknown"), 1);
  EXPECT_EQ(j.at("cells_free"), 1);
  EXPECT_EQ(j.at("cells_occupied"), 1);
  std::vector<std::uint8_t> other = {0, 100, 255, 51};
  EXPECT_NE(j.at("cells_crc32"), summary(grid_msg(other, 0.3)).at("cells_crc32")) << "one cell changes the CRC";
}

TEST(ReceivedMaps, InconsistentGridsAreRefusedNamingRobotAndCell) {
  std::vector<std::uint8_t> bad_value = {0, 100, 255, 101};
  try {
    to_grid(grid_msg(bad_value, 0.0));
    FAIL() << "a cell of 101 was accepted";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "grid from r7: cell 3 is 101 (0..100, or 255 for unknown)");
  }
  std::vector<std::uint8_t> too_few = {0, 100, 255};
  EXPECT_THROW(to_grid(grid_msg(too_few, 0.0)), std::invalid_argument);
}

TEST(ReceivedMaps, PickSlotsFieldForField) {
  semmap_msg_PickSlot slot{};
  slot.id = const_cast<char*>("R01-left-00-0");
  slot.rack = const_cast<char*>("R01");
  slot.side = const_cast<char*>("left");
  slot.x = 9.25;
  slot.y = -1.75;
  slot.z = 0.0;
  slot.yaw = 0.5;
  slot.along = 0.8;
  slot.depth = 1.2;
  slot.in_production = false;
  slot.score = 0.75;
  semmap_msg_PickSlots m{};
  m.robot_id = const_cast<char*>("r7");
  m.slots._buffer = &slot;
  m.slots._length = 1;
  m.slots._maximum = 1;
  const std::vector<PickSlot> slots = to_pick_slots(m);
  ASSERT_EQ(slots.size(), 1u);
  EXPECT_EQ(slots[0].id, "R01-left-00-0");
  EXPECT_EQ(slots[0].rack, "R01");
  EXPECT_EQ(slots[0].side, "left");
  EXPECT_EQ(slots[0].center_m, Eigen::Vector3d(9.25, -1.75, 0.0));
  EXPECT_EQ(slots[0].yaw_rad, 0.5);
  EXPECT_EQ(slots[0].along_m, 0.8);
  EXPECT_EQ(slots[0].depth_m, 1.2);
  EXPECT_FALSE(slots[0].in_production);
  EXPECT_EQ(slots[0].score, 0.75);
  EXPECT_EQ(summary(m).at("slots"), 1);
}

}  // namespace
}  // namespace semmap::interop
