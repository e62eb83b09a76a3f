// The shelf detector on small synthetic maps whose slots are known exactly: a floor, rack frames
// of 0.1 m square poles and beams between them.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "semmap/shelves/shelf_detector.hpp"

namespace semmap::shelves {
namespace {

void add_box_surface(PointCloud& cloud, Eigen::Vector3d lo, Eigen::Vector3d hi, double step) {
  // Steps counted, not summed: a sum drifts and doubles a column of points now and then.
  const auto count = [&](double a, double b) { return static_cast<int>(std::floor((b - a) / step + 1e-6)); };
  for (int i = 0, ni = count(lo.x(), hi.x()); i <= ni; ++i) {
    const double x = lo.x() + i * step;
    for (int j = 0, nj = count(lo.y(), hi.y()); j <= nj; ++j) {
      const double y = lo.y() + j * step;
      for (int k = 0, nk = count(lo.z(), hi.z()); k <= nk; ++k) {
        const double z = lo.z() + k * step;
        const bool surface = std::abs(x - lo.x()) < step / 2 || std::abs(x - hi.x()) < step / 2 || std::abs(y - lo.y()) < step / 2 ||
                             std::abs(y - hi.y()) < step / 2 || std::abs(z - lo.z()) < step / 2 || std::abs(z - hi.z()) < step / 2;
        if (surface) cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y), static_cast<float>(z));
      }
    }
  }
}

// A double rack along x from x0: `bays` bays of `spacing_m`, rows at y0 +- (1.3, 0.15), 5 m tall
// poles, beams at 1.5 and 3.0 m on the faces.
void add_double_rack(PointCloud& cloud, double x0, double y0, int bays, double spacing_m) {
  const double w = 0.1;
  for (int k = 0; k <= bays; ++k) {
    for (double v : {-1.3, -0.15, 0.15, 1.3}) {
      const double x = x0 + k * spacing_m, y = y0 + v;
      add_box_surface(cloud, {x - w / 2, y - w / 2, 0.0}, {x + w / 2, y + w / 2, 5.0}, 0.05);
    }
  }
  for (int k = 0; k < bays; ++k) {
    for (double v : {-1.3, 1.3}) {
      for (double z : {1.5, 3.0}) {
        add_box_surface(cloud, {x0 + k * spacing_m + w / 2, y0 + v - 0.05, z - 0.1}, {x0 + (k + 1) * spacing_m - w / 2, y0 + v + 0.05, z},
                        0.1);
      }
    }
  }
}

// A single rack along x from x0: `bays` bays of `spacing_m`, its two pole rows at y0 and
// y0 + 1.1 (the depth of one pallet), 5 m tall poles, beams at 1.5 and 3.0 m on both faces.
void add_single_rack(PointCloud& cloud, double x0, double y0, int bays, double spacing_m) {
  const double w = 0.1;
  for (int k = 0; k <= bays; ++k) {
    for (double v : {0.0, 1.1}) {
      const double x = x0 + k * spacing_m, y = y0 + v;
      add_box_surface(cloud, {x - w / 2, y - w / 2, 0.0}, {x + w / 2, y + w / 2, 5.0}, 0.05);
    }
  }
  for (int k = 0; k < bays; ++k) {
    for (double v : {0.0, 1.1}) {
      for (double z : {1.5, 3.0}) {
        add_box_surface(cloud, {x0 + k * spacing_m + w / 2, y0 + v - 0.05, z - 0.1}, {x0 + (k + 1) * spacing_m - w / 2, y0 + v + 0.05, z},
                        0.1);
      }
    }
  }
}

PointCloud warehouse_floor(double x1, double y1) {
  PointCloud cloud;
  cloud.frame_id = "map";
  for (double x = -2; x <= x1; x += 0.1) {
    for (double y = -4; y <= y1; y += 0.1) cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  }
  return cloud;
}

TEST(ShelfDetectorSynthetic, PlacesTheSlotsOfTwoDoubleRacksBayByBay) {
  PointCloud cloud = warehouse_floor(20, 12);
  add_double_rack(cloud, 0.0, 0.0, 5, 3.0);   // 5 bays x 3 slots x 2 sides = 30
  add_double_rack(cloud, 0.0, 5.6, 4, 3.0);   // aisle 2.9 m: 4 x 3 x 2 = 24
  ShelfOptions options;
  options.poles.shape.line_threshold = 0.75;
  const ShelfDetection d = detect_shelves(cloud, options);
  ASSERT_EQ(d.racks.size(), 2u);
  EXPECT_EQ(d.slots.size(), 54u);
  for (const auto& rack : d.racks) {
    EXPECT_TRUE(rack.double_sided);
    EXPECT_NEAR(rack.pole_spacing_m, 3.0, 0.01);
    EXPECT_NEAR(std::remainder(rack.yaw_rad, M_PI), 0.0, 0.01);
  }
  // The first slot of the first rack's right side: bay 0 spans 0.05..2.95 m, three slots of
  // 0.967 m; centred half a pallet depth in from the face at y = -1.35.
  bool found = false;
  for (const auto& s : d.slots) {
    if (std::abs(s.center_m.x() - 0.05 - 2.9 / 6) < 0.05 && std::abs(s.center_m.y() - (-1.35 + 0.6)) < 0.05) found = true;
  }
  EXPECT_TRUE(found);
}

// A single rack 0.45 m in front of a wall, as a lidar in the aisle maps it: the floor of the aisle,
// the rack, and the wall's face above the rack; not the floor the rack hides. Its slots open
// onto the aisle only (the strip behind it meets the wall and shows no floor): one row of them,
// not the two a double rack would have.
TEST(ShelfDetectorSynthetic, ASingleRackAgainstAWallOpensOntoTheAisleOnly) {
  PointCloud cloud;
  cloud.frame_id = "map";
  for (double x = -2; x <= 16; x += 0.1) {
    for (double y = -4; y < 1.9; y += 0.1) cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  }
  add_single_rack(cloud, 0.0, 2.0, 4, 2.7);  // rows at y = 2.0 (aisle side) and 3.1
  for (double x = -2; x <= 16; x += 0.05) {  // the wall's face, 0.45 m behind the back row
    for (double z = 0; z <= 5; z += 0.05) cloud.points.emplace_back(static_cast<float>(x), 3.6f, static_cast<float>(z));
  }
  ShelfOptions options;
  options.poles.shape.line_threshold = 0.75;
  const ShelfDetection d = detect_shelves(cloud, options);
  ASSERT_EQ(d.racks.size(), 1u);
  EXPECT_FALSE(d.racks[0].double_sided);
  EXPECT_NEAR(d.racks[0].pole_spacing_m, 2.7, 0.01);
  EXPECT_EQ(d.racks[0].bays, 4);
  // Along x (yaw 0), so the right face is the one at lower y: the aisle's. Both faces would put
  // the slots at nearly the same y (the rack is one pallet deep), so the side is what tells.
  EXPECT_NEAR(d.racks[0].yaw_rad, 0.0, 0.01);
  EXPECT_EQ(d.racks[0].accessible_sides, std::vector<std::string>{"right"});
  EXPECT_EQ(d.slots.size(), 4u * 3u);  // 4 bays x 3 pallets of pallet_along_m, one side
  for (const auto& slot : d.slots) {
    EXPECT_NEAR(slot.center_m.y(), 2.0 - 0.05 + 0.6, 0.05) << "slot " << slot.id << " not half a pallet in from the aisle face";
  }
}

// A double rack along the building's outer edge: beyond its right face nothing was ever seen (no
// floor, no structure within 6 m), so that face is closed and only the left one gets slots.
TEST(ShelfDetectorSynthetic, ADoubleRackFaceWithNothingSeenBeyondItIsClosed) {
  PointCloud cloud;
  cloud.frame_id = "map";
  for (double x = -2; x <= 18; x += 0.1) {
    for (double y = 1.5; y <= 8; y += 0.1) cloud.points.emplace_back(static_cast<float>(x), static_cast<float>(y), 0.0f);
  }
  add_double_rack(cloud, 0.0, 0.0, 5, 3.0);
  ShelfOptions options;
  options.poles.shape.line_threshold = 0.75;
  const ShelfDetection d = detect_shelves(cloud, options);
  ASSERT_EQ(d.racks.size(), 1u);
  EXPECT_TRUE(d.racks[0].double_sided);
  ASSERT_EQ(d.racks[0].accessible_sides.size(), 1u);
  EXPECT_EQ(d.racks[0].accessible_sides[0], "left");
  EXPECT_EQ(d.slots.size(), 5u * 3u);
  // Half a pallet in from the left face (y = 1.35); the row is measured from its poles' points,
  // which put it up to 0.05 m outwards.
  for (const auto& slot : d.slots) EXPECT_NEAR(slot.center_m.y(), 1.35 - 0.6, 0.08) << slot.id;
}

// Uprights with nothing between them (block stacks' corners, a row of columns, people) stand on
// a lattice as a rack's do, but no load beam joins them: not a rack. The same frames with beams,
// 6 m away, are one.
TEST(ShelfDetectorSynthetic, PolesWithoutBeamsBetweenThemAreNoRack) {
  PointCloud cloud = warehouse_floor(20, 14);
  add_double_rack(cloud, 0.0, 0.0, 5, 3.0);
  const double w = 0.1;
  for (int k = 0; k <= 5; ++k) {
    for (double v : {-1.3, -0.15, 0.15, 1.3}) {
      const double x = k * 3.0, y = 8.0 + v;
      add_box_surface(cloud, {x - w / 2, y - w / 2, 0.0}, {x + w / 2, y + w / 2, 5.0}, 0.05);
    }
  }
  ShelfOptions options;
  options.poles.shape.line_threshold = 0.75;
  const ShelfDetection d = detect_shelves(cloud, options);
  ASSERT_EQ(d.racks.size(), 1u);
  EXPECT_NEAR(d.racks[0].center_m.y(), 0.0, 0.1);
  EXPECT_DOUBLE_EQ(d.racks[0].beam_share, 1.0);
  EXPECT_EQ(d.slots.size(), 30u);
  bool noted = false;
  for (const auto& note : d.notes) noted = noted || note.find("no load beams") != std::string::npos;
  EXPECT_TRUE(noted);

  options.min_beam_share = 0.0;  // without the rule the bare frames pass as a second rack
  EXPECT_EQ(detect_shelves(cloud, options).racks.size(), 2u);
}

// A person or a pallet standing off a single rack's end, in line with its end frame, is one pole
// in a row of its own; taken as the rack's front row, it made the rack double (2.7 m deep) with
// slots in the aisle. A row of one pole is no row.
TEST(ShelfDetectorSynthetic, ALonePoleOffARacksEndIsNoRowOfIt) {
  PointCloud cloud = warehouse_floor(20, 8);
  add_single_rack(cloud, 0.0, 0.0, 6, 2.5);
  add_box_surface(cloud, {-0.05, -1.55, 0.0}, {0.05, -1.45, 1.8}, 0.05);
  ShelfOptions options;
  options.poles.shape.line_threshold = 0.75;
  options.min_pole_height_m = 1.0;
  const ShelfDetection d = detect_shelves(cloud, options);
  ASSERT_EQ(d.racks.size(), 1u);
  EXPECT_FALSE(d.racks[0].double_sided);
  EXPECT_NEAR(d.racks[0].depth_m, 1.2, 0.05);
  EXPECT_EQ(d.racks[0].bays, 6);
}

// Bays of 2.4 m whose goods edges stand at 1/3 and 2/3 of every other bay's pair: a lattice at
// 1.6 m (2/3 of the bay) holds every other frame and all the edges, 26 poles against the 2.4 m
// lattice's 24 (four frames of the back row hidden), and scored higher. The 2.4 m lattice holds
// 24/26 of its poles, which no lattice at 3/2 of a true one can: the bays are 2.4 m.
TEST(ShelfDetectorSynthetic, BaysAreNotTakenAtTwoThirdsOfTheirLength) {
  PointCloud cloud = warehouse_floor(32, 8);
  const double spacing = 2.4, w = 0.1, back_y = 1.1;
  const auto pole = [&](double x, double y) { add_box_surface(cloud, {x - w / 2, y - w / 2, 0.0}, {x + w / 2, y + w / 2, 5.0}, 0.05); };
  for (int k = 0; k <= 12; ++k) {
    pole(k * spacing, 0.0);
    if (k % 2 == 0 || k <= 4) pole(k * spacing, back_y);  // odd frames 5..11 of the back row hidden
  }
  for (int j = 0; j < 6; ++j) {
    pole(1.6 + 4.8 * j, 0.0);  // goods edges, front row only
    pole(3.2 + 4.8 * j, 0.0);
  }
  for (int k = 0; k < 12; ++k) {
    for (double y : {0.0, back_y}) {
      for (double z : {1.5, 3.0}) {
        add_box_surface(cloud, {k * spacing + w / 2, y - 0.05, z - 0.1}, {(k + 1) * spacing - w / 2, y + 0.05, z}, 0.1);
      }
    }
  }
  ShelfOptions options;
  options.poles.shape.line_threshold = 0.75;
  options.min_pole_height_m = 1.0;
  const ShelfDetection d = detect_shelves(cloud, options);
  ASSERT_EQ(d.racks.size(), 1u);
  EXPECT_NEAR(d.racks[0].pole_spacing_m, spacing, 0.01);
  EXPECT_EQ(d.racks[0].bays, 12);
}

TEST(ShelfDetectorSynthetic, AFloorWithoutPolesGivesNoSlotsAndSaysWhy) {
  const ShelfDetection d = detect_shelves(warehouse_floor(10, 10), ShelfOptions{});
  EXPECT_TRUE(d.slots.empty());
  EXPECT_TRUE(d.racks.empty());
  ASSERT_FALSE(d.notes.empty());
  EXPECT_NE(d.notes.back().find("no poles found"), std::string::npos) << d.notes.back();
}

TEST(ShelfDetectorSynthetic, DropsAndCountsNonFinitePoints) {
  PointCloud cloud = warehouse_floor(5, 5);
  cloud.points.emplace_back(NAN, 0.0f, 0.0f);
  cloud.points.emplace_back(0.0f, INFINITY, 0.0f);
  const ShelfDetection d = detect_shelves(cloud, ShelfOptions{});
  EXPECT_EQ(d.points_not_finite, 2u);
  EXPECT_NE(d.notes.front().find("2 points with NaN"), std::string::npos);
}

TEST(ShelfDetectorSynthetic, RefusesOptionsNamingTheField) {
  ShelfOptions options;
  options.aisle_width_m = -1.0;
  try {
    detect_shelves(warehouse_floor(2, 2), options);
    FAIL() << "no error";
  } catch (const std::invalid_argument& e) {
    EXPECT_NE(std::string(e.what()).find("aisle_width_m"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace semmap::shelves
