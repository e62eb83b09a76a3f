#include <gtest/gtest.h>

#include "semmap/core/config.hpp"
#include "semmap/shelves/slot_edits.hpp"
#include "test_files.hpp"

namespace semmap::shelves {
namespace {

std::vector<PickSlot> three_slots() {
  std::vector<PickSlot> slots(3);
  for (int i = 0; i < 3; ++i) {
    slots[i].id = "R01-left-00-" + std::to_string(i);
    slots[i].rack = "R01";
    slots[i].center_m = {1.0 * i, 0.0, 0.0};
  }
  return slots;
}

TEST(SlotEdits, RemovesByIdAndByPlaceAndAddsWhatStaffGive) {
  const std::string path = write_test_file("edits.yaml", R"(
remove:
  - {id: R01-left-00-0}
  - {x_m: 2.1, y_m: 0.1}
add:
  - {id: dock-1, x_m: 30, y_m: 4, yaw_deg: 90}
)");
  const SlotEdits edits = read_slot_edits(path, PickSlot{});
  const SlotEditOutcome out = apply_slot_edits(three_slots(), edits);
  EXPECT_EQ(out.removed, 2u);
  EXPECT_EQ(out.added, 1u);
  EXPECT_TRUE(out.unmatched.empty());
  ASSERT_EQ(out.slots.size(), 2u);
  EXPECT_EQ(out.slots[0].id, "R01-left-00-1");
  EXPECT_EQ(out.slots[1].id, "dock-1");
  EXPECT_NEAR(out.slots[1].yaw_rad, M_PI / 2, 1e-12);
  EXPECT_DOUBLE_EQ(out.slots[1].center_m.x(), 30.0);
}

TEST(SlotEdits, ReportsEditsThatMatchNothingInsteadOfDroppingThem) {
  const std::string path = write_test_file("stale.yaml", R"(
remove:
  - {id: R09-left-00-0}
  - {x_m: 50, y_m: 50}
add:
  - {id: R01-left-00-2, x_m: 5, y_m: 5}
)");
  const SlotEditOutcome out = apply_slot_edits(three_slots(), read_slot_edits(path, PickSlot{}));
  EXPECT_EQ(out.removed, 0u);
  EXPECT_EQ(out.added, 0u);
  EXPECT_EQ(out.slots.size(), 3u);
  ASSERT_EQ(out.unmatched.size(), 3u);
  EXPECT_NE(out.unmatched[0].find("R09-left-00-0"), std::string::npos);
  EXPECT_NE(out.unmatched[1].find("within 0.4 m"), std::string::npos);
  EXPECT_NE(out.unmatched[2].find("already has this id"), std::string::npos);
}

TEST(SlotEdits, RefusesMalformedEntriesNamingFileAndKey) {
  const auto message = [](const std::string& name, const std::string& text) {
    try {
      read_slot_edits(write_test_file(name, text), PickSlot{});
    } catch (const config::ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message("a.yaml", "remove:\n  - {id: x, x_m: 1, y_m: 2}\n").find("a.yaml"), std::string::npos);
  EXPECT_NE(message("b.yaml", "add:\n  - {x_m: 1, y_m: 2}\n").find("id"), std::string::npos);
  EXPECT_NE(message("c.yaml", "add:\n  - {id: a, x_m: 1, y_m: 2}\n  - {id: a, x_m: 3, y_m: 2}\n").find("duplicate"),
            std::string::npos);
  EXPECT_NE(message("d.yaml", "add:\n  - {id: a, x_m: 1, y_m: 2, along_m: -1}\n").find("along_m"), std::string::npos);
  EXPECT_NE(message("e.yaml", "remvoe: []\n").find("remvoe"), std::string::npos);
}

}  // namespace
}  // namespace semmap::shelves
