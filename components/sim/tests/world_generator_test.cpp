#include "semmap/sim/world_generator.hpp"

#include <cmath>

#include <gtest/gtest.h>

namespace semmap::sim {
namespace {

constexpr WorldKind kKinds[] = {WorldKind::kNarrow, WorldKind::kMixed, WorldKind::kOpen, WorldKind::kTwoHalls};

// The smallest distance from a point on a rack's open face to the route (m).
double open_face_to_route_m(const RackLane& rack, const std::vector<Eigen::Vector2d>& route, double v_face_m) {
  const Eigen::Vector2d along(std::cos(rack.yaw_rad), std::sin(rack.yaw_rad)), left(-along.y(), along.x());
  double worst = 0;
  for (double u = 0.5; u < rack.length_m() - 0.5; u += 1.0) {  // every metre along the face
    const Eigen::Vector2d p = rack.origin_m + along * u + left * v_face_m;
    double nearest = INFINITY;
    for (std::size_t i = 0; i + 1 < route.size(); ++i) {
      const Eigen::Vector2d a = route[i], ab = route[i + 1] - route[i];
      const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
      nearest = std::min(nearest, (a + ab * t - p).norm());
    }
    worst = std::max(worst, nearest);
  }
  return worst;
}

// Every kind over 5 seeds: the file reads back to the same world, the route keeps its clearance
// from every box, and passes every open rack face within 2.5 m (the places' aisle reach).
TEST(WorldGenerator, EveryWorldIsValidAndItsRouteServesEveryOpenFace) {
  for (WorldKind kind : kKinds) {
    for (std::uint32_t seed = 0; seed < 5; ++seed) {
      SCOPED_TRACE(std::string(to_string(kind)) + " seed " + std::to_string(seed));
      WorldGeneratorOptions options;
      options.seed = seed;
      options.kind = kind;
      const World w = generate_world(options);
      const World back = read_world(config::Node::from_string(world_to_yaml(w), "generated.yaml"));
      ASSERT_EQ(back.racks.size(), w.racks.size());
      ASSERT_EQ(back.structures.size(), w.structures.size());
      ASSERT_EQ(back.route_m.size(), w.route_m.size());
      EXPECT_EQ(back.halls.size(), kind == WorldKind::kTwoHalls ? 2u : 1u);
      for (std::size_t i = 0; i < w.racks.size(); ++i) {
        EXPECT_NEAR(back.racks[i].yaw_rad, w.racks[i].yaw_rad, 1e-6);
        EXPECT_NEAR(back.racks[i].pole_spacing_m, w.racks[i].pole_spacing_m, 1e-5);
        EXPECT_EQ(back.racks[i].double_sided, w.racks[i].double_sided);
        EXPECT_GE(w.racks[i].pole_spacing_m, 1.8);
        EXPECT_LE(w.racks[i].pole_spacing_m, 3.6);
      }
      const BuiltWorld built = build_world(back);
      EXPECT_TRUE(route_conflicts(built, options.route_clearance_m).empty());
      EXPECT_GE(w.racks.size(), 2u);
      EXPECT_GT(w.people.count, 0);
      for (const RackLane& rack : back.racks) {
        const double half = rack.depth_m() / 2;
        if (rack.double_sided || rack.open_side == "left") {
          EXPECT_LT(open_face_to_route_m(rack, back.route_m, half), 2.5) << rack.name;
        }
        if (rack.double_sided || rack.open_side == "right") {
          EXPECT_LT(open_face_to_route_m(rack, back.route_m, -half), 2.5) << rack.name;
        }
      }
    }
  }
}

TEST(WorldGenerator, TheSameOptionsGiveTheSameWorldAndKindsAreNamed) {
  WorldGeneratorOptions a;
  a.seed = 3;
  a.kind = WorldKind::kMixed;
  EXPECT_EQ(world_to_yaml(generate_world(a)), world_to_yaml(generate_world(a)));
  WorldGeneratorOptions b = a;
  b.seed = 4;
  EXPECT_NE(world_to_yaml(generate_world(a)), world_to_yaml(generate_world(b)));
  // mixed holds a rack turned 10-30 deg; narrow has single racks against both long walls.
  bool turned = false;
  for (const RackLane& r : generate_world(a).racks) turned = turned || (std::abs(r.yaw_rad) > 0.17 && std::abs(r.yaw_rad) < 0.53);
  EXPECT_TRUE(turned);
  for (WorldKind k : kKinds) EXPECT_EQ(world_kind_from_string(to_string(k)), k);
  EXPECT_FALSE(world_kind_from_string("wide"));
}

// A route drawn through a rack is found.
TEST(WorldGenerator, ARouteThroughARackConflicts) {
  WorldGeneratorOptions options;
  World w = generate_world(options);
  const RackLane& rack = w.racks[1];
  w.route_m = {rack.origin_m + Eigen::Vector2d(2, -5), rack.origin_m + Eigen::Vector2d(2, 5)};
  EXPECT_EQ(route_conflicts(build_world(w), 0.6), std::vector<std::size_t>{0});
}

}  // namespace
}  // namespace semmap::sim
