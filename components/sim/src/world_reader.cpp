// Reads config/worlds/*.yaml into a World, strictly (unknown keys and bad values name their key).
#include <cmath>

#include "semmap/core/bounded_file.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::sim {
namespace {

constexpr double kDegToRad = M_PI / 180.0;
// Walkers at any time: a warehouse hall holds hundreds; more is a typo, and each walker costs
// memory and time every step.
constexpr int kMaxWalkers = 100000;

Eigen::Vector2d read_xy(const config::Node& node, const std::string& key) {
  const std::vector<double> v = node.required_list<double>(key);
  if (v.size() != 2) node.fail(key, "expected [x, y] in metres, got " + std::to_string(v.size()) + " values");
  return {v[0], v[1]};
}

std::vector<Eigen::Vector2d> read_path(const config::Node& node, const std::string& key, std::size_t min_points) {
  std::vector<Eigen::Vector2d> path;
  const std::vector<double> flat = node.required_list<double>(key);
  if (flat.size() % 2 != 0 || flat.size() / 2 < min_points) {
    node.fail(key, "expected a flat list [x0, y0, x1, y1, ...] of at least " + std::to_string(min_points) + " points");
  }
  for (std::size_t i = 0; i < flat.size(); i += 2) path.emplace_back(flat[i], flat[i + 1]);
  return path;
}

Hall read_hall(const config::Node& n) {
  Hall h;
  h.name = n.required<std::string>("name");
  h.min_m = read_xy(n, "min_m");
  h.max_m = read_xy(n, "max_m");
  if ((h.max_m - h.min_m).minCoeff() <= 1.0) n.fail("max_m", "the hall must be more than 1 m in x and y beyond min_m");
  h.wall_height_m = n.optional("wall_height_m", h.wall_height_m);
  h.wall_thickness_m = n.optional("wall_thickness_m", h.wall_thickness_m);
  n.check(require_positive("wall_height_m", h.wall_height_m));
  n.check(require_positive("wall_thickness_m", h.wall_thickness_m));
  for (const config::Node& d : n.optional_children("doors")) {
    Door door;
    door.wall = d.required<std::string>("wall");
    if (door.wall != "south" && door.wall != "north" && door.wall != "west" && door.wall != "east") {
      d.fail("wall", "must be south, north, west or east (got " + door.wall + ")");
    }
    door.center_m = d.required<double>("center_m");
    door.width_m = d.optional("width_m", door.width_m);
    d.check(require_positive("width_m", door.width_m));
    h.doors.push_back(door);
  }
  return h;
}

RackLane read_rack(const config::Node& n, const PalletSize& pallet) {
  RackLane r;
  r.name = n.required<std::string>("name");
  r.origin_m = read_xy(n, "origin_m");
  r.yaw_rad = n.optional("yaw_deg", 0.0) * kDegToRad;
  r.bays = n.required<int>("bays");
  r.pole_spacing_m = n.optional("pole_spacing_m", r.pole_spacing_m);
  r.pole_width_m = n.optional("pole_width_m", r.pole_width_m);
  const std::string kind = n.optional<std::string>("kind", "double");
  if (kind != "double" && kind != "single") n.fail("kind", "must be double or single (got " + kind + ")");
  r.double_sided = kind == "double";
  r.open_side = n.optional<std::string>("open_side", r.open_side);
  if (r.open_side != "left" && r.open_side != "right") n.fail("open_side", "must be left or right");
  if (r.double_sided && n.has("open_side")) n.fail("open_side", "only single racks have one open side");
  r.side_depth_m = n.optional("side_depth_m", r.side_depth_m);
  r.flue_m = n.optional("flue_m", r.flue_m);
  r.height_m = n.optional("height_m", r.height_m);
  r.beam_levels_m = n.optional_list<double>("beam_levels_m", r.beam_levels_m);
  r.fill_ratio = n.optional("fill_ratio", r.fill_ratio);
  r.floor_fill_ratio = n.optional("floor_fill_ratio", r.floor_fill_ratio);
  r.in_production = n.optional("in_production", r.in_production);
  n.check(r.Validate(pallet));
  return r;
}

Structure read_structure(const config::Node& n) {
  static const char* const kKinds[] = {"pole_like", "clutter", "wall", "floor_pallet", "truck", "conveyor", "wrapper"};
  Structure s;
  s.kind = n.required<std::string>("kind");
  bool known = false;
  for (const char* k : kKinds) known = known || s.kind == k;
  if (!known) n.fail("kind", "unknown structure kind '" + s.kind + "' (pole_like, clutter, wall, floor_pallet, truck, conveyor, wrapper)");
  s.center_m = read_xy(n, "center_m");
  const std::vector<double> size = n.required_list<double>("size_m");
  if (size.size() != 3 || size[0] <= 0 || size[1] <= 0 || size[2] <= 0) {
    n.fail("size_m", "expected [x, y, height] in metres, all > 0");
  }
  s.size_m = {size[0], size[1], size[2]};
  s.yaw_rad = n.optional("yaw_deg", 0.0) * kDegToRad;
  s.z_min_m = n.optional("z_min_m", s.z_min_m);
  n.check(require_non_negative("z_min_m", s.z_min_m));
  return s;
}

}  // namespace

std::optional<OptionError> RackLane::Validate(const PalletSize& pallet) const {
  if (auto e = require_in_range("bays", bays, 1, 1000)) return e;
  if (auto e = require_positive("pole_width_m", pole_width_m)) return e;
  if (pole_spacing_m - pole_width_m < pallet.along_m) {
    return OptionError{"pole_spacing_m", "a bay must fit one pallet: pole_spacing_m - pole_width_m >= " +
                                             std::to_string(pallet.along_m) + " m"};
  }
  if (side_depth_m < pallet.depth_m) {
    return OptionError{"side_depth_m", "must be >= the pallet depth (" + std::to_string(pallet.depth_m) + " m)"};
  }
  if (auto e = require_non_negative("flue_m", flue_m)) return e;
  if (auto e = require_positive("height_m", height_m)) return e;
  for (double level : beam_levels_m) {
    if (level <= 0 || level >= height_m) return OptionError{"beam_levels_m", "every level must be in (0, height_m)"};
  }
  if (auto e = require_in_range("fill_ratio", fill_ratio, 0.0, 1.0)) return e;
  if (auto e = require_in_range("floor_fill_ratio", floor_fill_ratio, 0.0, 1.0)) return e;
  return std::nullopt;
}

World read_world(const config::Node& root) {
  World w;
  w.name = root.required<std::string>("name");
  w.seed = root.optional<std::uint32_t>("seed", w.seed);
  if (auto p = root.optional_child("pallet")) {
    w.pallet.along_m = p->optional("along_m", w.pallet.along_m);
    w.pallet.depth_m = p->optional("depth_m", w.pallet.depth_m);
    w.pallet.height_m = p->optional("height_m", w.pallet.height_m);
    p->check(require_positive("along_m", w.pallet.along_m));
    p->check(require_positive("depth_m", w.pallet.depth_m));
    p->check(require_positive("height_m", w.pallet.height_m));
  }
  for (const config::Node& h : root.required_children("halls")) w.halls.push_back(read_hall(h));
  for (const config::Node& r : root.optional_children("racks")) w.racks.push_back(read_rack(r, w.pallet));
  for (const config::Node& s : root.optional_children("structures")) w.structures.push_back(read_structure(s));
  for (const config::Node& g : root.optional_children("regions")) {
    Region region;
    region.name = g.required<std::string>("name");
    region.min_m = read_xy(g, "min_m");
    region.max_m = read_xy(g, "max_m");
    w.regions.push_back(region);
  }
  w.route_m = read_path(root, "route_m", 2);
  if (auto p = root.optional_child("people")) {
    w.people.count = p->optional("count", 0);
    w.people.speed_mps = p->optional("speed_mps", w.people.speed_mps);
    w.people.speed_spread_mps = p->optional("speed_spread_mps", w.people.speed_spread_mps);
    p->check(require_in_range("count", w.people.count, 0, kMaxWalkers));
    p->check(require_positive("speed_mps", w.people.speed_mps));
    for (const config::Node& f : p->optional_children("flows")) {
      PeopleFlow flow;
      flow.path_m = read_path(f, "path_m", 2);
      flow.weight = f.optional("weight", flow.weight);
      f.check(require_positive("weight", flow.weight));
      w.people.flows.push_back(flow);
    }
    if (w.people.count > 0 && w.people.flows.empty()) p->fail("flows", "walkers need at least one flow");
  }
  return w;
}

World read_world(const std::string& path) {
  checked_file_size(path);  // a fifo, device or huge file is refused before it is read
  const config::Node root = config::Node::load_file(path);
  World world = read_world(root);
  root.check_all_keys_used();
  return world;
}

}  // namespace semmap::sim
