#include "semmap/sim/world_generator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <stdexcept>

namespace semmap::sim {
namespace {

constexpr double kDeg = M_PI / 180.0;

class Draw {
 public:
  explicit Draw(std::seed_seq& sequence) : rng_(sequence) {}
  double uniform(double a, double b) { return std::uniform_real_distribution<double>(a, b)(rng_); }
  int integer(int a, int b) { return std::uniform_int_distribution<int>(a, b)(rng_); }
  bool chance(double p) { return uniform(0, 1) < p; }

 private:
  std::mt19937 rng_;
};

// What every rack of a site shares.
struct Site {
  double pole_width_m = 0.1;
  double side_depth_m = 1.25;
  double flue_m = 0.2;
  double aisle_m = 2.8;
  double height_m = 7.0;
  std::vector<double> beam_levels_m;
};

Site draw_site(Draw& draw) {
  Site s;
  s.pole_width_m = draw.uniform(0.06, 0.15);
  s.side_depth_m = draw.uniform(1.2, 1.4);
  s.aisle_m = draw.uniform(2.4, 3.4);
  const int levels = draw.integer(3, 5);
  const double first = draw.uniform(1.4, 1.8), step = draw.uniform(1.4, 1.8);
  for (int k = 0; k < levels; ++k) s.beam_levels_m.push_back(first + k * step);
  s.height_m = s.beam_levels_m.back() + 1.0;
  return s;
}

RackLane make_rack(Draw& draw, const Site& site, const std::string& name, const Eigen::Vector2d& origin_m, double yaw_rad,
                   double length_m, bool double_sided, const std::string& open_side) {
  RackLane r;
  r.name = name;
  r.origin_m = origin_m;
  r.yaw_rad = yaw_rad;
  r.pole_spacing_m = draw.uniform(1.8, 3.6);  // per rack: a site mixes bay widths
  r.bays = std::max(2, static_cast<int>(std::floor(length_m / r.pole_spacing_m)));
  r.pole_width_m = site.pole_width_m;
  r.double_sided = double_sided;
  r.open_side = open_side;
  r.side_depth_m = site.side_depth_m;
  r.flue_m = site.flue_m;
  r.height_m = site.height_m;
  r.beam_levels_m = site.beam_levels_m;
  r.fill_ratio = draw.uniform(0.5, 0.95);
  r.floor_fill_ratio = draw.uniform(0.3, 0.9);
  return r;
}

// A block of rack rows along x from x_back to x_front, from the hall's long wall at y_low up: a
// single rack against that wall, `doubles` double racks, a single rack against the far wall, aisles
// of site.aisle_m between. Returns the aisles' centre lines (y) and sets y_high, where the far wall
// stands; the racks are appended to the world.
std::vector<double> rack_rows(Draw& draw, const Site& site, World& world, const std::string& prefix, double x_back,
                              double x_front, double y_low, int doubles, double wall_thickness_m, double& y_high) {
  const double single = site.side_depth_m, dbl = 2 * site.side_depth_m + site.flue_m;
  // Single racks stand against the wall, or 0.3-0.7 m in front of it (issue 20: taken for doubles).
  const double gap_low = wall_thickness_m / 2 + (draw.chance(0.4) ? draw.uniform(0.3, 0.7) : 0.05);
  const double gap_high = wall_thickness_m / 2 + (draw.chance(0.4) ? draw.uniform(0.3, 0.7) : 0.05);
  const double length = x_front - x_back;
  std::vector<double> aisles;
  double y = y_low + gap_low;
  int k = 1;
  world.racks.push_back(make_rack(draw, site, prefix + std::to_string(k++), {x_back, y + single / 2}, 0.0, length, false, "left"));
  y += single;
  for (int d = 0; d < doubles; ++d) {
    aisles.push_back(y + site.aisle_m / 2);
    y += site.aisle_m;
    world.racks.push_back(make_rack(draw, site, prefix + std::to_string(k++), {x_back, y + dbl / 2}, 0.0, length, true, ""));
    y += dbl;
  }
  aisles.push_back(y + site.aisle_m / 2);
  y += site.aisle_m;
  world.racks.push_back(make_rack(draw, site, prefix + std::to_string(k++), {x_back, y + single / 2}, 0.0, length, false, "right"));
  y_high = y + single + gap_high;
  return aisles;
}

// Through every aisle, turning in the back cross aisle and in the front area alternately.
void serpentine(std::vector<Eigen::Vector2d>& route, const std::vector<double>& aisles, double x_back_turn,
                double x_front_turn, bool start_at_front) {
  bool at_front = start_at_front;
  for (double y : aisles) {
    const double from = at_front ? x_front_turn : x_back_turn, to = at_front ? x_back_turn : x_front_turn;
    route.emplace_back(from, y);
    route.emplace_back(to, y);
    at_front = !at_front;
  }
}

Structure structure(const std::string& kind, Eigen::Vector2d center_m, Eigen::Vector3d size_m, double yaw_rad = 0) {
  Structure s;
  s.kind = kind;
  s.center_m = center_m;
  s.size_m = size_m;
  s.yaw_rad = yaw_rad;
  return s;
}

// Block stacks (pallets on the floor, 1-3 high) in a grid inside [lo, hi].
void block_stacks(Draw& draw, World& world, const Eigen::Vector2d& lo, const Eigen::Vector2d& hi) {
  const int rows = std::max(1, static_cast<int>((hi.y() - lo.y()) / 1.6)), cols = std::max(1, static_cast<int>((hi.x() - lo.x()) / 1.0));
  for (int r = 0; r < rows; ++r) {
    for (int c = 0; c < cols; ++c) {
      if (!draw.chance(0.7)) continue;
      world.structures.push_back(structure("floor_pallet", {lo.x() + 0.5 + c * 1.0, lo.y() + 0.8 + r * 1.6},
                                           {0.8, 1.2, 1.2 * draw.integer(1, 3)}));
    }
  }
}

void people_flows(Draw& draw, World& world, const std::vector<std::vector<Eigen::Vector2d>>& paths) {
  world.people.count = draw.integer(4, 10);
  world.people.speed_mps = draw.uniform(1.0, 1.4);
  for (const auto& path : paths) world.people.flows.push_back({path, static_cast<double>(draw.integer(1, 4))});
}

Hall hall(const std::string& name, Eigen::Vector2d min_m, Eigen::Vector2d max_m) {
  Hall h;
  h.name = name;
  h.min_m = min_m;
  h.max_m = max_m;
  h.wall_height_m = 10.0;
  return h;
}

World narrow(Draw& draw, const WorldGeneratorOptions& o) {
  World w;
  const Site site = draw_site(draw);
  const double back = draw.uniform(3.5, 5.0), front = draw.uniform(8.0, 14.0), length = draw.uniform(30.0, 60.0);
  double width = 0;
  const std::vector<double> aisles = rack_rows(draw, site, w, "R", back, back + length, 0, draw.integer(3, 7), 0.3, width);
  w.halls.push_back(hall("hall", {0, 0}, {back + length + front, width}));
  const double x_goods = back + length;
  block_stacks(draw, w, {x_goods + front - 3.2, 2.0}, {x_goods + front - 0.6, width / 2 - 1.0});
  serpentine(w.route_m, aisles, back / 2, x_goods + front / 2 - 1.0, true);
  w.regions.push_back({"racks", {0, 0}, {x_goods, width}});
  w.regions.push_back({"goods_area", {x_goods, 0}, {x_goods + front, width}});
  people_flows(draw, w, {{{back / 2, 2}, {back / 2, width - 2}}, {{x_goods + 2, 2}, {x_goods + 2, width - 2}},
                         {{x_goods - 10, aisles[aisles.size() / 2]}, {x_goods + 2, aisles[aisles.size() / 2]}}});
  (void)o;
  return w;
}

World mixed(Draw& draw, const WorldGeneratorOptions& o) {
  World w;
  const Site site = draw_site(draw);
  const double back = draw.uniform(3.5, 5.0), length = draw.uniform(25.0, 40.0), open = draw.uniform(28.0, 36.0);
  const double x_block = back + length, x_end = x_block + open;
  double width = 0;
  const std::vector<double> aisles = rack_rows(draw, site, w, "R", back, x_block, 0, draw.integer(4, 6), 0.3, width);
  w.halls.push_back(hall("hall", {0, 0}, {x_end, width}));
  // The open floor: a free-standing double rack turned 10-30 deg either way, in its middle.
  const double yaw = (draw.chance(0.5) ? 1 : -1) * draw.uniform(10.0, 30.0) * kDeg;
  const double rack_length = draw.uniform(12.0, 18.0), depth = 2 * site.side_depth_m + site.flue_m;
  const Eigen::Vector2d centre(x_block + open / 2, width / 2);
  const Eigen::Vector2d along(std::cos(yaw), std::sin(yaw)), left(-std::sin(yaw), std::cos(yaw));
  w.racks.push_back(make_rack(draw, site, "T1", centre - along * rack_length / 2, yaw, rack_length, true, ""));
  const double L = w.racks.back().length_m();
  const Eigen::Vector2d start = centre - along * rack_length / 2;
  // Route: the aisles, then out into the open floor and once round the turned rack at 1.8 m.
  serpentine(w.route_m, aisles, back / 2, x_block + 2.0, aisles.size() % 2 == 0);
  const double off = depth / 2 + 1.8;
  const Eigen::Vector2d corners[] = {start - along * 1.8 - left * off, start + along * (L + 1.8) - left * off,
                                     start + along * (L + 1.8) + left * off, start - along * 1.8 + left * off};
  if (!w.route_m.empty() && w.route_m.back().x() < x_block) w.route_m.emplace_back(x_block + 2.0, w.route_m.back().y());
  w.route_m.emplace_back(x_block + 2.0, corners[0].y());
  for (const Eigen::Vector2d& c : corners) w.route_m.push_back(c);
  w.route_m.push_back(corners[0]);
  // Around it: block stacks along the far wall, columns, a truck, a conveyor overhead.
  block_stacks(draw, w, {x_end - 3.4, 2.0}, {x_end - 0.8, width - 2.0});
  for (double y = 6.0; y < width - 4; y += draw.uniform(7.0, 10.0)) {
    w.structures.push_back(structure("pole_like", {x_block + 3.8, y}, {0.5, 0.5, 10}));
  }
  w.structures.push_back(structure("truck", {x_end - 8.0, 5.0}, {2.5, 1.0, 1.2}, draw.uniform(-0.5, 0.5)));
  Structure conveyor = structure("conveyor", {x_block + open / 2, width - 2.2}, {open * 0.6, 1.0, 0.4});
  conveyor.z_min_m = 2.5;
  w.structures.push_back(conveyor);
  w.regions.push_back({"racks", {0, 0}, {x_block, width}});
  w.regions.push_back({"open_floor", {x_block, 0}, {x_end, width}});
  people_flows(draw, w, {{{back / 2, 2}, {back / 2, width - 2}}, {{x_block + 2.5, 2}, {x_block + 2.5, width - 2}},
                         {{x_block + 2.5, 1.5}, {x_end - 5, 1.5}}});
  (void)o;
  return w;
}

World open_hall(Draw& draw, const WorldGeneratorOptions& o) {
  World w;
  const Site site = draw_site(draw);
  const double length = draw.uniform(40.0, 70.0), width = draw.uniform(25.0, 40.0);
  w.halls.push_back(hall("hall", {0, 0}, {length + 8.0, width}));
  const double t = w.halls[0].wall_thickness_m;
  const double x0 = 4.0, x1 = 4.0 + length;
  const double gap_low = t / 2 + (draw.chance(0.5) ? draw.uniform(0.3, 0.7) : 0.05);
  const double gap_high = t / 2 + (draw.chance(0.5) ? draw.uniform(0.3, 0.7) : 0.05);
  w.racks.push_back(make_rack(draw, site, "S1", {x0, gap_low + site.side_depth_m / 2}, 0.0, length, false, "left"));
  w.racks.push_back(make_rack(draw, site, "S2", {x0, width - gap_high - site.side_depth_m / 2}, 0.0, length, false, "right"));
  const double y_low = gap_low + site.side_depth_m + site.aisle_m / 2 + 0.3;
  const double y_high = width - gap_high - site.side_depth_m - site.aisle_m / 2 - 0.3;
  // Along both rack faces and back, with a pass through the open floor's middle.
  w.route_m = {{2.0, y_low}, {x1 + 2.0, y_low}, {x1 + 2.0, width / 2}, {2.0, width / 2}, {2.0, y_high}, {x1 + 2.0, y_high}};
  // Open floor between the lanes y_low + 2.5 .. width / 2 - 2 and width / 2 + 2 .. y_high - 2.5.
  block_stacks(draw, w, {x0 + 4.0, y_low + 2.5}, {x0 + 4.0 + draw.uniform(6.0, 14.0), width / 2 - 2.0});
  w.structures.push_back(structure("truck", {x1 - 6.0, (width / 2 + y_high) / 2}, {2.5, 1.0, 1.2}, draw.uniform(-1.0, 1.0)));
  for (int c = 0; c < draw.integer(2, 6); ++c) {
    w.structures.push_back(structure("clutter", {draw.uniform(x0 + 20.0, x1 - 4.0), draw.uniform(width / 2 + 2.5, y_high - 2.5)},
                                     {draw.uniform(0.3, 1.5), draw.uniform(0.3, 1.5), draw.uniform(0.5, 2.0)},
                                     draw.uniform(0, M_PI)));
  }
  w.regions.push_back({"hall", {0, 0}, {length + 8.0, width}});
  people_flows(draw, w, {{{2.0, 2.0}, {2.0, width - 2.0}}, {{x1 + 2.0, 2.0}, {x1 + 2.0, width - 2.0}},
                         {{6.0, width / 2}, {x1, width / 2}}});
  (void)o;
  return w;
}

World two_halls(Draw& draw, const WorldGeneratorOptions& o) {
  World w;
  const Site site = draw_site(draw);  // one site: both halls' rows line up with the door between them
  const int doubles = draw.integer(2, 5);
  double width = 0;
  const double door_w = 4.0;
  double x = 0;
  std::vector<double> aisles[2];
  double x_back[2] = {0, 0}, x_front[2] = {0, 0};
  for (int h = 0; h < 2; ++h) {
    const double back = draw.uniform(3.5, 5.0), length = draw.uniform(20.0, 35.0), front = draw.uniform(6.0, 9.0);
    const std::string name = h == 0 ? "hall_a" : "hall_b";
    // Racks run west to east; hall A's goods area is at its east end (by the door), hall B's at its west end.
    const double rack_x0 = h == 0 ? x + back : x + front, rack_x1 = rack_x0 + length;
    double hall_width = 0;
    aisles[h] = rack_rows(draw, site, w, h == 0 ? "A" : "B", rack_x0, rack_x1, 0, doubles, 0.3, hall_width);
    width = std::max(width, hall_width);
    w.halls.push_back(hall(name, {x, 0}, {x + back + length + front, hall_width}));
    Hall& hl = w.halls.back();
    x_back[h] = h == 0 ? x + back / 2 : rack_x1 + back / 2;
    x_front[h] = h == 0 ? rack_x1 + front / 2 : x + front / 2;
    w.regions.push_back({name, hl.min_m, hl.max_m});
    x = hl.max_m.x();
  }
  // The halls' widths differ by their racks' wall gaps: both take the wider, the door in the middle.
  for (Hall& hl : w.halls) hl.max_m.y() = width;
  for (Region& g : w.regions) g.max_m.y() = width;
  const double door_y = width / 2;
  w.halls[0].doors.push_back({"east", door_y, door_w});
  w.halls[1].doors.push_back({"west", door_y, door_w});
  // Hall A's aisles, ending at its front; through the door; hall B's aisles from its front.
  serpentine(w.route_m, aisles[0], x_back[0], x_front[0], aisles[0].size() % 2 == 0);
  if (w.route_m.back().x() != x_front[0]) w.route_m.emplace_back(x_front[0], w.route_m.back().y());
  w.route_m.emplace_back(x_front[0], door_y);
  w.route_m.emplace_back(x_front[1], door_y);
  serpentine(w.route_m, aisles[1], x_back[1], x_front[1], true);
  people_flows(draw, w, {{{x_front[0], 2}, {x_front[0], width - 2}}, {{x_front[0], door_y}, {x_front[1], door_y}},
                         {{x_front[1], 2}, {x_front[1], width - 2}}});
  (void)o;
  return w;
}

// Distance from the segment a-b to an upright box's footprint (0 when they touch), exact: in the
// box's frame, the segment clipped against the rectangle (Liang-Barsky) or else the nearest of the
// endpoints to the rectangle and the corners to the segment.
double segment_box_distance_m(const Eigen::Vector2d& a_m, const Eigen::Vector2d& b_m, const Box& box) {
  const double c = std::cos(box.yaw_rad), s = std::sin(box.yaw_rad);
  const auto local = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d d = p - box.center_m.head<2>();
    return Eigen::Vector2d(c * d.x() + s * d.y(), -s * d.x() + c * d.y());
  };
  const Eigen::Vector2d a = local(a_m), b = local(b_m), h = box.half_size_m.head<2>();
  const Eigen::Vector2d ab = b - a;
  double t0 = 0, t1 = 1;
  bool inside = true;
  for (int axis = 0; axis < 2 && inside; ++axis) {
    for (double sign : {-1.0, 1.0}) {
      const double p = sign * ab[axis], q = h[axis] - sign * a[axis];
      if (p == 0) {
        if (q < 0) inside = false;
      } else if (p < 0) {
        t0 = std::max(t0, q / p);
      } else {
        t1 = std::min(t1, q / p);
      }
    }
  }
  if (inside && t0 <= t1) return 0.0;
  const auto to_rectangle = [&](const Eigen::Vector2d& p) {
    return Eigen::Vector2d(std::max(std::abs(p.x()) - h.x(), 0.0), std::max(std::abs(p.y()) - h.y(), 0.0)).norm();
  };
  const auto to_segment = [&](const Eigen::Vector2d& p) {
    const double t = ab.squaredNorm() > 0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
    return (a + ab * t - p).norm();
  };
  double best = std::min(to_rectangle(a), to_rectangle(b));
  for (double sx : {-1.0, 1.0}) {
    for (double sy : {-1.0, 1.0}) best = std::min(best, to_segment(Eigen::Vector2d(sx * h.x(), sy * h.y())));
  }
  return best;
}

}  // namespace

std::optional<WorldKind> world_kind_from_string(const std::string& text) {
  if (text == "narrow") return WorldKind::kNarrow;
  if (text == "mixed") return WorldKind::kMixed;
  if (text == "open") return WorldKind::kOpen;
  if (text == "two-halls") return WorldKind::kTwoHalls;
  return std::nullopt;
}

const char* to_string(WorldKind kind) {
  switch (kind) {
    case WorldKind::kNarrow: return "narrow";
    case WorldKind::kMixed: return "mixed";
    case WorldKind::kOpen: return "open";
    case WorldKind::kTwoHalls: return "two-halls";
  }
  return "?";
}

World generate_world(const WorldGeneratorOptions& options) {
  // The kind is mixed into the seed (as a second word of the seed sequence, so no two seeds or
  // kinds share a draw), and seed N of two kinds are unrelated draws.
  std::seed_seq sequence{options.seed, static_cast<std::uint32_t>(options.kind) + 1u};
  Draw draw(sequence);
  World w = options.kind == WorldKind::kNarrow ? narrow(draw, options)
          : options.kind == WorldKind::kMixed  ? mixed(draw, options)
          : options.kind == WorldKind::kOpen   ? open_hall(draw, options)
                                               : two_halls(draw, options);
  w.name = std::string("generated_") + to_string(options.kind) + "_" + std::to_string(options.seed);
  w.seed = options.seed ^ 0x5eed5eedu;  // the simulator's own draws (pallets, people), apart from the layout's
  for (const RackLane& rack : w.racks) {
    if (auto e = rack.Validate(w.pallet)) throw std::logic_error("generate_world: rack " + rack.name + ": " + e->field + " " + e->rule);
  }
  // Clutter the route would pass too close to is left out (drawn positions may fall on it).
  const BuiltWorld walls_and_racks = build_world(World{w.name, w.halls, w.racks, {}, {}, w.route_m, {}, w.pallet, w.seed});
  if (!route_conflicts(walls_and_racks, options.route_clearance_m).empty()) {
    throw std::logic_error("generate_world: the route of " + w.name + " passes a wall or rack");
  }
  std::vector<Structure> kept;
  for (const Structure& s : w.structures) {
    World one{w.name, {}, {}, {s}, {}, w.route_m, {}, w.pallet, w.seed};
    if (route_conflicts(build_world(one), options.route_clearance_m).empty()) kept.push_back(s);
  }
  w.structures = std::move(kept);
  return w;
}

namespace {

std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.10g", std::abs(v) < 5e-11 ? 0.0 : v);
  return text;
}

std::string xy(const Eigen::Vector2d& p) { return "[" + number(p.x()) + ", " + number(p.y()) + "]"; }

std::string path(const std::vector<Eigen::Vector2d>& points) {
  std::string out = "[";
  for (std::size_t i = 0; i < points.size(); ++i) out += (i ? ", " : "") + number(points[i].x()) + ", " + number(points[i].y());
  return out + "]";
}

}  // namespace

std::string world_to_yaml(const World& w) {
  std::string out = "# Drawn by semmap generate-world (components/sim/src/world_generator.cpp).\n";
  out += "name: " + w.name + "\nseed: " + std::to_string(w.seed) + "\n";
  out += "pallet: {along_m: " + number(w.pallet.along_m) + ", depth_m: " + number(w.pallet.depth_m) +
         ", height_m: " + number(w.pallet.height_m) + "}\nhalls:\n";
  for (const Hall& h : w.halls) {
    out += "  - name: " + h.name + "\n    min_m: " + xy(h.min_m) + "\n    max_m: " + xy(h.max_m) +
           "\n    wall_height_m: " + number(h.wall_height_m) + "\n    wall_thickness_m: " + number(h.wall_thickness_m) + "\n";
    if (!h.doors.empty()) {
      out += "    doors:\n";
      for (const Door& d : h.doors) {
        out += "      - {wall: " + d.wall + ", center_m: " + number(d.center_m) + ", width_m: " + number(d.width_m) + "}\n";
      }
    }
  }
  if (!w.racks.empty()) out += "racks:\n";
  for (const RackLane& r : w.racks) {
    std::string levels;
    for (double l : r.beam_levels_m) levels += (levels.empty() ? "" : ", ") + number(l);
    out += "  - {name: " + r.name + ", origin_m: " + xy(r.origin_m) + ", yaw_deg: " + number(r.yaw_rad * 180.0 / M_PI) +
           ", bays: " + std::to_string(r.bays) + ", kind: " + (r.double_sided ? "double" : "single") +
           (r.double_sided ? "" : ", open_side: " + r.open_side) + ",\n     pole_spacing_m: " + number(r.pole_spacing_m) +
           ", pole_width_m: " + number(r.pole_width_m) + ", side_depth_m: " + number(r.side_depth_m) +
           ", flue_m: " + number(r.flue_m) + ", height_m: " + number(r.height_m) + ", beam_levels_m: [" + levels +
           "],\n     fill_ratio: " + number(r.fill_ratio) + ", floor_fill_ratio: " + number(r.floor_fill_ratio) +
           (r.in_production ? "" : ", in_production: false") + "}\n";
  }
  if (!w.structures.empty()) out += "structures:\n";
  for (const Structure& s : w.structures) {
    out += "  - {kind: " + s.kind + ", center_m: " + xy(s.center_m) + ", size_m: [" + number(s.size_m.x()) + ", " +
           number(s.size_m.y()) + ", " + number(s.size_m.z()) + "], yaw_deg: " + number(s.yaw_rad * 180.0 / M_PI) +
           (s.z_min_m > 0 ? ", z_min_m: " + number(s.z_min_m) : "") + "}\n";
  }
  if (!w.regions.empty()) out += "regions:\n";
  for (const Region& g : w.regions) out += "  - {name: " + g.name + ", min_m: " + xy(g.min_m) + ", max_m: " + xy(g.max_m) + "}\n";
  out += "route_m: " + path(w.route_m) + "\n";
  if (w.people.count > 0) {
    out += "people:\n  count: " + std::to_string(w.people.count) + "\n  speed_mps: " + number(w.people.speed_mps) +
           "\n  speed_spread_mps: " + number(w.people.speed_spread_mps) + "\n  flows:\n";
    for (const PeopleFlow& f : w.people.flows) out += "    - {path_m: " + path(f.path_m) + ", weight: " + number(f.weight) + "}\n";
  }
  return out;
}

std::vector<std::size_t> route_conflicts(const BuiltWorld& world, double clearance_m) {
  std::vector<std::size_t> conflicts;
  const auto& route = world.world.route_m;
  for (std::size_t i = 0; i + 1 < route.size(); ++i) {
    for (const Box& box : world.boxes) {
      if (segment_box_distance_m(route[i], route[i + 1], box) < clearance_m) {
        conflicts.push_back(i);
        break;
      }
    }
  }
  return conflicts;
}

}  // namespace semmap::sim
