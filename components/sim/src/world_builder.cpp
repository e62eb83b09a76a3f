#include <cmath>
#include <cstdio>
#include <random>

#include "semmap/sim/ground_truth.hpp"

namespace semmap::sim {
namespace {

constexpr double kBeamHeightM = 0.12;
constexpr double kBeamDepthM = 0.06;
// Goods stick out a little past the aisle face, which is what hides poles behind stored packages.
constexpr double kGoodsOverhangM = 0.08;

Box box_in_rack(const RackLane& rack, double u0, double u1, double v0, double v1, double z0, double z1,
                SurfaceLabel label) {
  Box b;
  const Eigen::Vector2d c = rack_to_map(rack, (u0 + u1) / 2, (v0 + v1) / 2);
  b.center_m = {c.x(), c.y(), (z0 + z1) / 2};
  b.half_size_m = {std::abs(u1 - u0) / 2, std::abs(v1 - v0) / 2, (z1 - z0) / 2};
  b.yaw_rad = rack.yaw_rad;
  b.label = label;
  return b;
}

void add_hall_walls(const Hall& hall, std::vector<Box>& boxes) {
  const double t = hall.wall_thickness_m, h = hall.wall_height_m;
  struct Side {
    const char* name;
    Eigen::Vector2d from, to;
  };
  const Side sides[] = {{"south", {hall.min_m.x(), hall.min_m.y()}, {hall.max_m.x(), hall.min_m.y()}},
                        {"north", {hall.min_m.x(), hall.max_m.y()}, {hall.max_m.x(), hall.max_m.y()}},
                        {"west", {hall.min_m.x(), hall.min_m.y()}, {hall.min_m.x(), hall.max_m.y()}},
                        {"east", {hall.max_m.x(), hall.min_m.y()}, {hall.max_m.x(), hall.max_m.y()}}};
  for (const Side& side : sides) {
    const double length = (side.to - side.from).norm();
    // Split the wall at its doors: a list of [start, end] pieces along it.
    std::vector<std::pair<double, double>> pieces = {{-t, length + t}};
    for (const Door& door : hall.doors) {
      if (door.wall != side.name) continue;
      std::vector<std::pair<double, double>> next;
      for (auto [a, b] : pieces) {
        const double d0 = door.center_m - door.width_m / 2, d1 = door.center_m + door.width_m / 2;
        if (d1 <= a || d0 >= b) {
          next.emplace_back(a, b);
          continue;
        }
        if (d0 > a) next.emplace_back(a, d0);
        if (d1 < b) next.emplace_back(d1, b);
      }
      pieces = next;
    }
    const Eigen::Vector2d dir = (side.to - side.from) / length;
    for (auto [a, b] : pieces) {
      Box wall;
      const Eigen::Vector2d c = side.from + dir * ((a + b) / 2);
      wall.center_m = {c.x(), c.y(), h / 2};
      wall.half_size_m = {(b - a) / 2, t / 2, h / 2};
      wall.yaw_rad = std::atan2(dir.y(), dir.x());
      wall.label = SurfaceLabel::kWall;
      boxes.push_back(wall);
    }
  }
}

SurfaceLabel structure_label(const std::string& kind) {
  if (kind == "pole_like") return SurfaceLabel::kPoleLike;
  if (kind == "wall") return SurfaceLabel::kWall;
  if (kind == "floor_pallet") return SurfaceLabel::kPallet;
  return SurfaceLabel::kClutter;
}

}  // namespace

Eigen::Vector2d rack_to_map(const RackLane& rack, double u_m, double v_m) {
  const Eigen::Vector2d along(std::cos(rack.yaw_rad), std::sin(rack.yaw_rad));
  const Eigen::Vector2d left(-along.y(), along.x());
  return rack.origin_m + along * u_m + left * v_m;
}

int slots_per_bay(const RackLane& rack, const PalletSize& pallet) {
  return static_cast<int>(std::floor((rack.pole_spacing_m - rack.pole_width_m) / pallet.along_m + 1e-9));
}

BuiltWorld build_world(const World& world) {
  BuiltWorld built;
  built.world = world;
  std::mt19937 rng(world.seed);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  for (const Hall& hall : world.halls) add_hall_walls(hall, built.boxes);

  const PalletSize& pallet = world.pallet;
  for (const RackLane& rack : world.racks) {
    const double L = rack.length_m(), D = rack.depth_m(), w = rack.pole_width_m;
    // Sides: a double rack spans v in [-D/2, D/2] with faces at both; a single rack spans
    // [-D/2, D/2] too, open on one face only.
    struct SideFrame {
      const char* name;
      double face_v, back_v, sign;  // sign: +1 when the face looks to +v (left)
    };
    std::vector<SideFrame> sides;
    if (rack.double_sided) {
      sides.push_back({"left", D / 2, rack.flue_m / 2, +1});
      sides.push_back({"right", -D / 2, -rack.flue_m / 2, -1});
    } else if (rack.open_side == "left") {
      sides.push_back({"left", D / 2, -D / 2, +1});
    } else {
      sides.push_back({"right", -D / 2, D / 2, -1});
    }
    RackBox rb;
    rb.name = rack.name;
    rb.center_m = rack_to_map(rack, L / 2, 0);
    rb.yaw_rad = rack.yaw_rad;
    rb.length_m = L;
    rb.depth_m = D;
    rb.height_m = rack.height_m;
    rb.double_sided = rack.double_sided;
    rb.in_production = rack.in_production;
    built.racks.push_back(rb);

    const int per_bay = slots_per_bay(rack, pallet);
    for (const SideFrame& side : sides) {
      const double s = side.sign;
      // Poles at the face and at the back of this side's frames.
      for (int k = 0; k <= rack.bays; ++k) {
        const double u = k * rack.pole_spacing_m;
        for (double v : {side.face_v - s * w / 2, side.back_v + s * w / 2}) {
          built.boxes.push_back(box_in_rack(rack, u - w / 2, u + w / 2, v - w / 2, v + w / 2, 0, rack.height_m,
                                            SurfaceLabel::kRackPole));
          built.poles_m.push_back(rack_to_map(rack, u, v));
        }
      }
      for (int k = 0; k < rack.bays; ++k) {
        const double u0 = k * rack.pole_spacing_m + w / 2, u1 = (k + 1) * rack.pole_spacing_m - w / 2;
        // Beams along face and back at every level.
        for (double level : rack.beam_levels_m) {
          for (double v : {side.face_v - s * kBeamDepthM / 2, side.back_v + s * kBeamDepthM / 2}) {
            built.boxes.push_back(box_in_rack(rack, u0, u1, v - kBeamDepthM / 2, v + kBeamDepthM / 2, level - kBeamHeightM,
                                              level, SurfaceLabel::kRackBeam));
          }
        }
        // Slots: evenly spaced in the free span, centred half a pallet depth in from the face.
        const double v_center = side.face_v - s * pallet.depth_m / 2;
        for (int j = 0; j < per_bay; ++j) {
          const double u = u0 + (u1 - u0) * (j + 0.5) / per_bay;
          PickSlot slot;
          char id[96];
          std::snprintf(id, sizeof(id), "%s-%s-%02d-%d", rack.name.c_str(), side.name, k, j);
          slot.id = id;
          slot.rack = rack.name;
          slot.side = side.name;
          slot.bay = k;
          const Eigen::Vector2d c = rack_to_map(rack, u, v_center);
          slot.center_m = {c.x(), c.y(), 0.0};
          slot.yaw_rad = rack.yaw_rad;
          slot.along_m = pallet.along_m;
          slot.depth_m = pallet.depth_m;
          slot.in_production = rack.in_production;
          built.pick_slots.push_back(slot);
          // Goods: on the floor slot and on each beam level, drawn by the fill ratios.
          std::vector<double> levels;
          if (unit(rng) < rack.floor_fill_ratio) levels.push_back(0.0);
          for (double level : rack.beam_levels_m) {
            if (unit(rng) < rack.fill_ratio) levels.push_back(level);
          }
          for (double z0 : levels) {
            const double top = std::min(z0 + pallet.height_m, rack.height_m);
            const double face = side.face_v + s * kGoodsOverhangM;
            built.boxes.push_back(box_in_rack(rack, u - pallet.along_m / 2, u + pallet.along_m / 2,
                                              std::min(face, face - s * pallet.depth_m),
                                              std::max(face, face - s * pallet.depth_m), z0, top, SurfaceLabel::kPallet));
          }
        }
      }
    }
  }
  built.structure_boxes_begin = built.boxes.size();
  for (const Structure& st : world.structures) {
    Box b;
    b.center_m = {st.center_m.x(), st.center_m.y(), st.z_min_m + st.size_m.z() / 2};
    b.half_size_m = st.size_m / 2;
    b.yaw_rad = st.yaw_rad;
    b.label = structure_label(st.kind);
    built.boxes.push_back(b);
  }
  return built;
}

}  // namespace semmap::sim
