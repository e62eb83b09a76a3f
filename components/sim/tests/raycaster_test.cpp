#include "semmap/sim/raycaster.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <random>
#include <vector>

#include <gtest/gtest.h>

namespace semmap::sim {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

Box make_box(Eigen::Vector3d centre, Eigen::Vector3d half, double yaw = 0.0,
             SurfaceLabel label = SurfaceLabel::kClutter) {
  Box b;
  b.center_m = centre;
  b.half_size_m = half;
  b.yaw_rad = yaw;
  b.label = label;
  return b;
}

const Eigen::Vector3d kX{1.0, 0.0, 0.0};

// ---- Single boxes ----------------------------------------------------------------------------

TEST(Raycaster, AxisAlignedBoxHitDistance) {
  // Box x in [4, 6], y in [-1, 1], z in [0, 2]; ray along +x at z = 1 enters at x = 4.
  const Raycaster rc({make_box({5, 0, 1}, {1, 1, 1}, 0.0, SurfaceLabel::kPallet)}, false);
  const auto hit = rc.cast({0, 0, 1}, kX, 0.1, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->range_m, 4.0);
  EXPECT_EQ(hit->box_index, 0);
  EXPECT_EQ(hit->label, SurfaceLabel::kPallet);
  EXPECT_FALSE(hit->dynamic);
  // From the other side along -x: enters at x = 6, 4 m from x = 10.
  const auto back = rc.cast({10, 0.5, 0.5}, -kX, 0.1, 100.0);
  ASSERT_TRUE(back);
  EXPECT_DOUBLE_EQ(back->range_m, 4.0);
  // Diagonal in the xy plane: (0, -4) + t (1, 1) / sqrt 2 enters the face x = 4 at y = 0.
  const auto diag = rc.cast({0, -4, 1}, Eigen::Vector3d(1, 1, 0).normalized(), 0.1, 100.0);
  ASSERT_TRUE(diag);
  EXPECT_NEAR(diag->range_m, 4.0 * std::sqrt(2.0), 1e-12);
  // Beside the box.
  EXPECT_FALSE(rc.cast({0, 1.5, 1}, kX, 0.1, 100.0));
  EXPECT_EQ(rc.node_count(), 1u);
}

TEST(Raycaster, YawedBoxHitDistanceByHand) {
  // A 2 x 2 box turned 45 deg about z is a diamond |x - 5| + |y| <= sqrt 2. A ray along +x at
  // y = 0.5 meets its edge at x = 5 - sqrt 2 + 0.5.
  const Box diamond = make_box({5, 0, 1}, {1, 1, 1}, 45 * kDeg);
  const Raycaster rc({diamond}, false);
  const auto hit = rc.cast({0, 0.5, 1}, kX, 0.1, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_NEAR(hit->range_m, 5.5 - std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(*intersect_box(diamond, {0, 0.5, 1}, kX, 100.0), 5.5 - std::sqrt(2.0), 1e-12);
  // Along -y from (5.5, 10): enters where 0.5 + |y| = sqrt 2.
  const auto down_y = rc.cast({5.5, 10, 1}, Eigen::Vector3d(0, -1, 0), 0.1, 100.0);
  ASSERT_TRUE(down_y);
  EXPECT_NEAR(down_y->range_m, 10.0 - (std::sqrt(2.0) - 0.5), 1e-12);
  // Near a corner of the box's world bounds [5 -+ sqrt 2] x [-+ sqrt 2], but outside the diamond.
  EXPECT_FALSE(rc.cast({5 - std::sqrt(2.0) + 0.1, std::sqrt(2.0) - 0.1, 5}, {0, 0, -1}, 0.1, 100.0));
  EXPECT_TRUE(rc.cast({5 - std::sqrt(2.0) + 0.1, 0.1, 5}, {0, 0, -1}, 0.1, 100.0));
  // A 30 deg box, ray along the box's own x axis through its centre: enters at 10 - hx.
  const Box turned = make_box({10 * std::cos(30 * kDeg), 10 * std::sin(30 * kDeg), 1}, {2, 0.5, 1}, 30 * kDeg);
  const auto along = Raycaster({turned}, false)
                         .cast({0, 0, 1}, Eigen::Vector3d(std::cos(30 * kDeg), std::sin(30 * kDeg), 0), 0.1, 100.0);
  ASSERT_TRUE(along);
  EXPECT_NEAR(along->range_m, 8.0, 1e-12);
}

TEST(Raycaster, Floor) {
  const Raycaster rc({}, true);
  EXPECT_EQ(rc.node_count(), 0u);
  // From 1.2 m, 15 deg down: t = 1.2 / sin 15 deg.
  const Eigen::Vector3d d(std::cos(15 * kDeg), 0, -std::sin(15 * kDeg));
  const auto hit = rc.cast({0, 0, 1.2}, d, 0.5, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->range_m, -1.2 / d.z());
  EXPECT_EQ(hit->label, SurfaceLabel::kFloor);
  EXPECT_EQ(hit->box_index, -1);
  EXPECT_FALSE(hit->dynamic);
  // Straight down.
  EXPECT_DOUBLE_EQ(rc.cast({3, 4, 2}, {0, 0, -1}, 0.5, 100.0)->range_m, 2.0);
  // Horizontal and upward rays never meet it; nor do rays from below; nor without the floor.
  EXPECT_FALSE(rc.cast({0, 0, 1.2}, kX, 0.5, 100.0));
  EXPECT_FALSE(rc.cast({0, 0, 1.2}, {0, 0, 1}, 0.5, 100.0));
  EXPECT_FALSE(rc.cast({0, 0, -1}, {0, 0, 1}, 0.5, 100.0));
  EXPECT_FALSE(Raycaster({}, false).cast({0, 0, 1.2}, d, 0.5, 100.0));
  // A box resting on the floor is hit before the floor behind it.
  const Raycaster with_box({make_box({5, 0, 0.5}, {0.5, 0.5, 0.5})}, true);
  const auto box_hit = with_box.cast({0, 0, 1}, Eigen::Vector3d(1, 0, -0.1).normalized(), 0.5, 100.0);
  ASSERT_TRUE(box_hit);
  EXPECT_EQ(box_hit->box_index, 0);
  EXPECT_NEAR(box_hit->range_m, 4.5 * std::sqrt(1.01), 1e-12);
}

TEST(Raycaster, MinAndMaxRange) {
  const Raycaster rc({make_box({5, 0, 1}, {1, 1, 1})}, true);
  const Eigen::Vector3d o(0, 0, 1);
  EXPECT_TRUE(rc.cast(o, kX, 0.5, 4.0));                  // t = 4 = max: inside (min, max]
  EXPECT_FALSE(rc.cast(o, kX, 0.5, 4.0 - 1e-9));          // just short
  EXPECT_FALSE(rc.cast(o, kX, 4.0, 100.0));               // t = 4 = min: excluded ...
  EXPECT_FALSE(rc.cast(o, kX, 5.0, 100.0));               // ... and the exit at 6 is not a hit
  EXPECT_DOUBLE_EQ(rc.cast(o, kX, 4.0 - 1e-9, 100.0)->range_m, 4.0);
  EXPECT_FALSE(rc.cast(o, kX, 0.5, 0.5));                 // empty interval
  // Floor: from 2 m straight down, t = 2.
  EXPECT_TRUE(rc.cast({0, 0, 2}, {0, 0, -1}, 0.5, 2.0));
  EXPECT_FALSE(rc.cast({0, 0, 2}, {0, 0, -1}, 0.5, 1.999));
  EXPECT_FALSE(rc.cast({0, 0, 2}, {0, 0, -1}, 2.0, 100.0));
  // A box entered within min range is passed through; the box behind it is seen.
  const Raycaster two({make_box({1, 0, 1}, {0.5, 1, 1}), make_box({5, 0, 1}, {1, 1, 1})}, false);
  const auto behind = two.cast(o, kX, 0.6, 100.0);
  ASSERT_TRUE(behind);
  EXPECT_EQ(behind->box_index, 1);
  EXPECT_DOUBLE_EQ(behind->range_m, 4.0);
  EXPECT_EQ(two.cast(o, kX, 0.4, 100.0)->box_index, 0);
}

TEST(Raycaster, NearestOfOverlappingBoxes) {
  // Three overlapping boxes along +x, given far to near; the nearest entry wins whatever the order.
  std::vector<Box> boxes = {make_box({7, 0, 1}, {2, 1, 1}, 0.0, SurfaceLabel::kWall),         // enters 5
                            make_box({5, 0, 1}, {1.5, 0.5, 0.5}, 0.3, SurfaceLabel::kPallet),  // yawed
                            make_box({4, 0, 1}, {1, 2, 2}, 0.0, SurfaceLabel::kRackPole)};      // enters 3
  for (int i = 0; i < 20; ++i) boxes.push_back(make_box({20.0 + i, 5, 1}, {0.4, 0.4, 0.4}));  // elsewhere
  const Raycaster rc(boxes, true);
  const auto hit = rc.cast({0, 0, 1}, kX, 0.5, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->box_index, 2);
  EXPECT_EQ(hit->label, SurfaceLabel::kRackPole);
  EXPECT_DOUBLE_EQ(hit->range_m, 3.0);
  // Without it, the yawed box: along y = 0 its frame has x' = (x - 5) cos 0.3, y' = -(x - 5) sin 0.3;
  // the ray enters where both |x'| <= 1.5 and |y'| <= 0.5 first hold.
  boxes.erase(boxes.begin() + 2);
  const auto second = Raycaster(boxes, true).cast({0, 0, 1}, kX, 0.5, 100.0);
  ASSERT_TRUE(second);
  EXPECT_EQ(second->box_index, 1);
  EXPECT_NEAR(second->range_m, 5.0 - std::min(1.5 / std::cos(0.3), 0.5 / std::sin(0.3)), 1e-12);
  // Exact tie (two boxes sharing the front face): the lower index wins.
  const Raycaster tie({make_box({5, 0, 1}, {1, 1, 1}), make_box({6, 0, 1}, {2, 0.5, 0.5})}, false);
  EXPECT_EQ(tie.cast({0, 0, 1}, kX, 0.5, 100.0)->box_index, 0);
  const Raycaster tie2({make_box({6, 0, 1}, {2, 0.5, 0.5}), make_box({5, 0, 1}, {1, 1, 1})}, false);
  EXPECT_EQ(tie2.cast({0, 0, 1}, kX, 0.5, 100.0)->box_index, 0);
}

TEST(Raycaster, DynamicBoxInFrontAndBehind) {
  const Raycaster rc({make_box({10, 0, 1}, {1, 1, 1}, 0.0, SurfaceLabel::kWall)}, true);
  const Eigen::Vector3d o(0, 0, 1);
  const std::vector<Box> front = {make_box({30, 30, 1}, {0.3, 0.3, 0.9}, 0.0, SurfaceLabel::kPerson),
                                  make_box({5, 0, 0.9}, {0.3, 0.2, 0.9}, 0.0, SurfaceLabel::kPerson)};
  const auto hit = rc.cast(o, kX, 0.5, 100.0, front);
  ASSERT_TRUE(hit);
  EXPECT_TRUE(hit->dynamic);
  EXPECT_EQ(hit->box_index, 1);
  EXPECT_EQ(hit->label, SurfaceLabel::kPerson);
  EXPECT_DOUBLE_EQ(hit->range_m, 4.7);
  const std::vector<Box> behind = {make_box({15, 0, 0.9}, {0.3, 0.2, 0.9}, 0.0, SurfaceLabel::kPerson)};
  const auto wall = rc.cast(o, kX, 0.5, 100.0, behind);
  ASSERT_TRUE(wall);
  EXPECT_FALSE(wall->dynamic);
  EXPECT_EQ(wall->box_index, 0);
  EXPECT_EQ(wall->label, SurfaceLabel::kWall);
  EXPECT_DOUBLE_EQ(wall->range_m, 9.0);
  // cast_many agrees, also with more dynamic boxes than one internal chunk.
  std::vector<Box> crowd;
  for (int i = 0; i < 150; ++i) crowd.push_back(make_box({40.0 + i, 20, 0.9}, {0.3, 0.3, 0.9}, 0.1 * i));
  crowd.push_back(front[1]);
  const std::vector<Eigen::Vector3d> dirs = {kX, Eigen::Vector3d(0, 1, 0), Eigen::Vector3d(0, -1, -0.2).normalized()};
  std::vector<std::optional<RayHit>> hits(dirs.size());
  rc.cast_many(o, dirs, 0.5, 100.0, hits, crowd);
  ASSERT_TRUE(hits[0]);
  EXPECT_TRUE(hits[0]->dynamic);
  EXPECT_EQ(hits[0]->box_index, 150);
  EXPECT_DOUBLE_EQ(hits[0]->range_m, 4.7);
  EXPECT_FALSE(hits[1]);
  ASSERT_TRUE(hits[2]);
  EXPECT_EQ(hits[2]->label, SurfaceLabel::kFloor);
}

TEST(Raycaster, OriginInsideBoxSeesNothingOfThatBox) {
  // The rule: a ray starting inside a box reports no hit from that box (its exit is no hit).
  const Box room = make_box({0, 0, 1}, {2, 2, 1}, 0.4);
  const Raycaster rc({room, make_box({10, 0, 1}, {1, 1, 1})}, false);
  EXPECT_FALSE(rc.cast({0, 0, 1}, Eigen::Vector3d(0, 1, 0), 0.1, 100.0));
  const auto through = rc.cast({0, 0, 1}, kX, 0.1, 100.0);  // passes out of the room to the box behind
  ASSERT_TRUE(through);
  EXPECT_EQ(through->box_index, 1);
  EXPECT_DOUBLE_EQ(through->range_m, 9.0);
  // The same as a dynamic box.
  const std::vector<Box> dyn = {room};
  EXPECT_FALSE(Raycaster({}, false).cast({0, 0, 1}, Eigen::Vector3d(0, 1, 0), 0.1, 100.0, dyn));
  // intersect_box keeps its meaning: from inside, the distance to the exit (face x = 2 here).
  EXPECT_DOUBLE_EQ(*intersect_box(make_box({0, 0, 1}, {2, 2, 1}), {0, 0, 1}, kX, 100.0), 2.0);
  EXPECT_FALSE(intersect_box(make_box({0, 0, 1}, {2, 2, 1}), {0, 0, 1}, kX, 1.5));
  // On the surface, looking in: also no hit (t = 0 is not > min range).
  EXPECT_FALSE(Raycaster({make_box({0, 0, 1}, {2, 2, 1})}, false).cast({-2, 0, 1}, kX, 0.0, 100.0));
}

TEST(Raycaster, RaysParallelToFaces) {
  const Box b = make_box({5, 0, 1}, {1, 1, 1});
  const Raycaster rc({b}, true);
  // Inside the y and z slabs, direction components exactly 0 (and -0): no inf * 0 trouble.
  const auto hit = rc.cast({0, 0.3, 1.5}, Eigen::Vector3d(1, -0.0, 0.0), 0.1, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_DOUBLE_EQ(hit->range_m, 4.0);
  // Grazing: exactly along the face y = 1 (boxes are closed) and the edge y = 1, z = 2.
  EXPECT_DOUBLE_EQ(rc.cast({0, 1, 1}, kX, 0.1, 100.0)->range_m, 4.0);
  EXPECT_DOUBLE_EQ(rc.cast({0, 1, 2}, kX, 0.1, 100.0)->range_m, 4.0);
  EXPECT_DOUBLE_EQ(*intersect_box(b, {0, 1, 2}, kX, 100.0), 4.0);
  // Just outside the face: a miss.
  EXPECT_FALSE(rc.cast({0, 1 + 1e-12, 1}, kX, 0.1, 100.0));
  EXPECT_FALSE(rc.cast({0, -1 - 1e-12, 1}, kX, 0.1, 100.0));
  EXPECT_FALSE(rc.cast({0, 0, 2 + 1e-12}, kX, 0.1, 100.0));
  // Vertical rays: onto the top, and beside the box.
  EXPECT_DOUBLE_EQ(rc.cast({5.5, 0.5, 10}, {0, 0, -1}, 0.1, 100.0)->range_m, 8.0);
  const auto beside = rc.cast({6.5, 0, 10}, {0, 0, -1}, 0.1, 100.0);
  ASSERT_TRUE(beside);
  EXPECT_EQ(beside->label, SurfaceLabel::kFloor);
  EXPECT_DOUBLE_EQ(beside->range_m, 10.0);
  // Origin on a face plane with the ray along it (0 * inf in a naive slab test) and subnormal components.
  EXPECT_DOUBLE_EQ(rc.cast({0, -1, 0}, Eigen::Vector3d(1, 1e-310, 0), 0.1, 100.0)->range_m, 4.0);
  EXPECT_DOUBLE_EQ(*intersect_box(b, {0, -1, 0}, kX, 100.0), 4.0);
  // A yawed box along its rotated face: direction components in the box frame are ~1e-17, not 0.
  const double yaw = 30 * kDeg;
  const Eigen::Vector3d along(std::cos(yaw), std::sin(yaw), 0);
  const Box yawed = make_box({0, 0, 1}, {1, 1, 1}, yaw);
  const Eigen::Vector3d start = Eigen::Vector3d(0, 0, 1) - 5 * along + 0.5 * Eigen::Vector3d(-std::sin(yaw), std::cos(yaw), 0);
  const auto y_hit = Raycaster({yawed}, false).cast(start, along, 0.1, 100.0);
  ASSERT_TRUE(y_hit);
  EXPECT_NEAR(y_hit->range_m, 4.0, 1e-12);
  for (const auto& h : {hit, y_hit}) EXPECT_TRUE(std::isfinite(h->range_m));
}

// ---- Against brute force ---------------------------------------------------------------------

// A box with its yaw's cosine and sine, in plain numbers (the reference loop runs 10^8 times).
struct TrigBox {
  double centre[3];
  double half[3];
  double c, s;
};

std::vector<TrigBox> with_trig(const std::vector<Box>& boxes) {
  std::vector<TrigBox> out;
  for (const Box& b : boxes) {
    out.push_back({{b.center_m.x(), b.center_m.y(), b.center_m.z()},
                   {b.half_size_m.x(), b.half_size_m.y(), b.half_size_m.z()},
                   std::cos(b.yaw_rad),
                   std::sin(b.yaw_rad)});
  }
  return out;
}

// An independent slab test in the box frame (divisions, explicit parallel case): the ray's
// interval [t0, t1] inside the box, or false.
bool reference_interval(const TrigBox& b, const double* o, const double* d, double& t0, double& t1) {
  const double px = o[0] - b.centre[0], py = o[1] - b.centre[1];
  const double lo[3] = {b.c * px + b.s * py, -b.s * px + b.c * py, o[2] - b.centre[2]};
  const double ld[3] = {b.c * d[0] + b.s * d[1], -b.s * d[0] + b.c * d[1], d[2]};
  t0 = -std::numeric_limits<double>::infinity();
  t1 = std::numeric_limits<double>::infinity();
  for (int a = 0; a < 3; ++a) {
    const double h = b.half[a];
    if (ld[a] == 0.0) {
      if (std::abs(lo[a]) > h) return false;
      continue;
    }
    const double ta = (-h - lo[a]) / ld[a], tb = (h - lo[a]) / ld[a];
    t0 = std::max(t0, std::min(ta, tb));
    t1 = std::min(t1, std::max(ta, tb));
    if (t0 > t1) return false;
  }
  return true;
}

struct Reference {
  double t = std::numeric_limits<double>::infinity();
  int index = -1;  // -2: floor
  bool dynamic = false;
  int inside = 0;  // boxes holding the origin
};

// Every box one by one, with the documented rules: hit at the entry, within (min, max]; a box
// holding the origin (entry <= 0 < exit) gives nothing; ties to the lower index, boxes before the floor.
Reference brute_force(const std::vector<TrigBox>& boxes, const std::vector<TrigBox>& dyn, const Eigen::Vector3d& o,
                      const Eigen::Vector3d& d, double min_r, double max_r) {
  Reference best;
  const double op[3] = {o.x(), o.y(), o.z()}, dp[3] = {d.x(), d.y(), d.z()};
  auto offer = [&](const TrigBox& b, int i, bool is_dyn) {
    double t0 = 0, t1 = 0;
    if (!reference_interval(b, op, dp, t0, t1)) return;
    if (t0 <= 0 && t1 > 0) {
      ++best.inside;
      return;
    }
    if (t0 > min_r && t0 <= max_r && t0 < best.t) {
      best.t = t0;
      best.index = i;
      best.dynamic = is_dyn;
    }
  };
  for (std::size_t i = 0; i < boxes.size(); ++i) offer(boxes[i], static_cast<int>(i), false);
  for (std::size_t i = 0; i < dyn.size(); ++i) offer(dyn[i], static_cast<int>(i), true);
  if (o.z() > 0 && d.z() < 0) {
    const double t = -o.z() / d.z();
    if (t > min_r && t <= max_r && t < best.t) {
      best.t = t;
      best.index = -2;
      best.dynamic = false;
    }
  }
  return best;
}

TEST(Raycaster, MatchesBruteForceOnRandomWorld) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> ux(0, 100), uy(0, 100), uz(0, 8), uh(0.05, 1.5), uyaw(-kPi, kPi);
  std::vector<Box> boxes;
  for (int i = 0; i < 5000; ++i) {
    const double hz = uh(rng);
    boxes.push_back(make_box({ux(rng), uy(rng), uz(rng) + hz}, {uh(rng), uh(rng), hz},
                             i % 5 == 0 ? 0.0 : uyaw(rng), static_cast<SurfaceLabel>(1 + i % 7)));
  }
  std::vector<Box> people;
  for (int i = 0; i < 30; ++i) {
    people.push_back(make_box({ux(rng), uy(rng), 0.9}, {0.3, 0.25, 0.9}, uyaw(rng), SurfaceLabel::kPerson));
  }
  const Raycaster rc(boxes, true);
  const std::vector<TrigBox> ref_boxes = with_trig(boxes), ref_people = with_trig(people), no_people;
  const std::vector<Box> nobody;
  EXPECT_GT(rc.node_count(), 5000u / 4);
  EXPECT_LT(rc.node_count(), 2 * 5000u);

  std::normal_distribution<double> un(0, 1);
  std::uniform_real_distribution<double> umin(0, 1), umax(1, 60);
  int hits = 0, box_hits = 0, floor_hits = 0, dyn_hits = 0, inside = 0;
  for (int k = 0; k < 20000; ++k) {
    const Eigen::Vector3d o(ux(rng), uy(rng), uz(rng) + 0.1);
    const Eigen::Vector3d d = Eigen::Vector3d(un(rng), un(rng), un(rng)).normalized();
    const double min_r = umin(rng), max_r = umax(rng);
    const bool use_people = k % 2 == 0;
    const std::vector<Box>& dyn = use_people ? people : nobody;
    const Reference ref = brute_force(ref_boxes, use_people ? ref_people : no_people, o, d, min_r, max_r);
    inside += ref.inside;
    const auto hit = rc.cast(o, d, min_r, max_r, dyn);
    ASSERT_EQ(hit.has_value(), ref.index != -1) << "ray " << k;
    if (!hit) continue;
    ++hits;
    ASSERT_NEAR(hit->range_m, ref.t, 1e-9) << "ray " << k;
    if (ref.index == -2) {
      ++floor_hits;
      ASSERT_EQ(hit->box_index, -1) << "ray " << k;
      ASSERT_EQ(hit->label, SurfaceLabel::kFloor);
    } else {
      ref.dynamic ? ++dyn_hits : ++box_hits;
      ASSERT_EQ(hit->box_index, ref.index) << "ray " << k;
      ASSERT_EQ(hit->dynamic, ref.dynamic) << "ray " << k;
      ASSERT_EQ(hit->label, (ref.dynamic ? people : boxes)[static_cast<std::size_t>(ref.index)].label);
    }
  }
  // The world is dense enough that all kinds of outcome occur often.
  EXPECT_GT(box_hits, 5000);
  EXPECT_GT(floor_hits, 1000);
  EXPECT_GT(dyn_hits, 10);
  EXPECT_GT(20000 - hits, 1000);
  EXPECT_GT(inside, 100);  // rays starting inside boxes are part of the check
}

TEST(Raycaster, CastManyEqualsCast) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(0, 30), uh(0.1, 1.0), uyaw(-kPi, kPi);
  std::vector<Box> boxes;
  for (int i = 0; i < 500; ++i) boxes.push_back(make_box({u(rng), u(rng), uh(rng)}, {uh(rng), uh(rng), uh(rng)}, uyaw(rng)));
  std::vector<Box> people;
  for (int i = 0; i < 20; ++i) people.push_back(make_box({u(rng), u(rng), 0.9}, {0.3, 0.3, 0.9}, uyaw(rng)));
  const Raycaster rc(boxes, true);
  std::vector<Eigen::Vector3d> dirs;
  for (int ring = 0; ring < 16; ++ring) {
    for (int j = 0; j < 360; ++j) {
      const double el = (-15 + 2 * ring) * kDeg, az = j * kDeg;
      dirs.emplace_back(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    }
  }
  const Eigen::Vector3d o(15, 15, 1.2);
  std::vector<std::optional<RayHit>> hits(dirs.size());
  rc.cast_many(o, dirs, 0.5, 100.0, hits, people);
  for (std::size_t i = 0; i < dirs.size(); ++i) {
    const auto one = rc.cast(o, dirs[i], 0.5, 100.0, people);
    ASSERT_EQ(one.has_value(), hits[i].has_value());
    if (!one) continue;
    EXPECT_EQ(one->range_m, hits[i]->range_m);
    EXPECT_EQ(one->box_index, hits[i]->box_index);
    EXPECT_EQ(one->dynamic, hits[i]->dynamic);
  }
}

TEST(Raycaster, DegenerateInputs) {
  // Many boxes with the same centre (no plane separates them) and copies of one box.
  std::vector<Box> same;
  for (int i = 0; i < 100; ++i) same.push_back(make_box({5, 0, 1}, {0.1 + 0.01 * i, 0.1 + 0.01 * i, 0.5}));
  const Raycaster rc(same, false);
  const auto hit = rc.cast({0, 0, 1}, kX, 0.1, 100.0);
  ASSERT_TRUE(hit);
  EXPECT_EQ(hit->box_index, 99);
  EXPECT_NEAR(hit->range_m, 5 - 1.09, 1e-12);
  const Raycaster copies(std::vector<Box>(50, make_box({5, 0, 1}, {1, 1, 1})), false);
  EXPECT_EQ(copies.cast({0, 0, 1}, kX, 0.1, 100.0)->box_index, 0);  // ties: lowest index
  // Copy and move keep working.
  Raycaster copy = rc;
  Raycaster moved = std::move(copy);
  EXPECT_EQ(moved.cast({0, 0, 1}, kX, 0.1, 100.0)->box_index, 99);
}

}  // namespace
}  // namespace semmap::sim
