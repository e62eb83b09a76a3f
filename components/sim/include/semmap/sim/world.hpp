#pragma once
// A warehouse world as its YAML file describes it (config/worlds/*.yaml), and what is built from
// it: the boxes the lidar sees, the racks and their pick-slots (ground truth), place regions.
// Metres and radians in the map frame; z up, floor at z = 0.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "semmap/core/config.hpp"
#include "semmap/sim/box.hpp"

namespace semmap::sim {

struct PalletSize {
  double along_m = 0.8;   // along the rack face (EUR pallet: the 0.8 m side)
  double depth_m = 1.2;   // into the rack
  double height_m = 1.2;  // pallet with goods
};

struct Door {
  std::string wall;        // south (y = 0), north, west (x = 0), east
  double center_m = 0.0;   // along that wall from its low corner
  double width_m = 3.0;
};

struct Hall {
  std::string name;
  Eigen::Vector2d min_m{0, 0};   // corner of the rectangle
  Eigen::Vector2d max_m{50, 30};
  double wall_height_m = 8.0;
  double wall_thickness_m = 0.3;
  std::vector<Door> doors;
};

// One lane of racks. The rack's long axis starts at `origin_m` and runs along `yaw_rad`; a double
// rack is open on both long sides, a single rack on its `open_side` only (the other against a wall).
struct RackLane {
  std::string name;
  Eigen::Vector2d origin_m{0, 0};  // one end of the rack's centreline
  double yaw_rad = 0.0;            // direction of the long axis
  int bays = 5;
  double pole_spacing_m = 3.0;     // between consecutive poles along a face
  double pole_width_m = 0.1;       // square cross-section
  bool double_sided = true;
  std::string open_side = "left";  // single racks: "left" (+90° from yaw) or "right"
  double side_depth_m = 1.25;      // depth of one side, aisle face to back (a double rack is 2 x this + flue)
  double flue_m = 0.2;             // gap between the two backs of a double rack
  double height_m = 6.0;
  std::vector<double> beam_levels_m = {1.6, 3.2, 4.8};
  double fill_ratio = 0.7;         // share of beam places holding a pallet (these hide poles)
  double floor_fill_ratio = 0.5;   // share of floor-level slots holding a pallet
  bool in_production = true;       // pick-slots counted as production slots

  std::optional<OptionError> Validate(const PalletSize& pallet) const;
  double length_m() const { return bays * pole_spacing_m; }
  double depth_m() const { return double_sided ? 2 * side_depth_m + flue_m : side_depth_m; }
};

// Structure that is not a rack.
struct Structure {
  std::string kind;                 // pole_like, clutter, wall, floor_pallet, truck, conveyor, wrapper
  Eigen::Vector2d center_m{0, 0};
  Eigen::Vector3d size_m{0.3, 0.3, 3.0};  // x, y (before yaw), height
  double yaw_rad = 0.0;
  double z_min_m = 0.0;             // conveyors and signs float above the floor
};

// A labelled region for place categories (e.g. which hall).
struct Region {
  std::string name;
  Eigen::Vector2d min_m{0, 0};
  Eigen::Vector2d max_m{0, 0};
};

struct PeopleFlow {
  std::vector<Eigen::Vector2d> path_m;  // a walker goes along it and back
  double weight = 1.0;                  // share of walkers on this flow
};

struct PeopleOptions {
  int count = 0;                  // walkers at any time
  double speed_mps = 1.2;
  double speed_spread_mps = 0.2;
  std::vector<PeopleFlow> flows;
};

struct World {
  std::string name;
  std::vector<Hall> halls;
  std::vector<RackLane> racks;
  std::vector<Structure> structures;
  std::vector<Region> regions;
  std::vector<Eigen::Vector2d> route_m;  // robot waypoints
  PeopleOptions people;
  PalletSize pallet;
  std::uint32_t seed = 1;
};

// Reads a world file strictly: every error names the file, line and key.
World read_world(const std::string& path);
World read_world(const config::Node& root);

}  // namespace semmap::sim
