#pragma once
// Warehouses drawn at random from a wide family (`semmap generate-world`), so that the semantic
// layers are measured on worlds nobody tuned them on (issue 20). Every world is valid by
// construction: racks stand inside their hall and apart, and the robot's route runs along the
// middle of every aisle and round every free-standing rack, clear of every box.
//
// Kinds (each site draws its own sizes; racks draw their own pole spacing):
//   narrow     rows of racks along the hall: single racks against the long walls (or 0.3-0.7 m in
//              front of them), double racks between, aisles 2.4-3.4 m, a back cross aisle and a
//              goods area with block stacks;
//   mixed      a narrow block in part of the hall and open floor: a free-standing double rack turned
//              10-30 deg, block stacks, columns, a truck and a conveyor;
//   open       single racks along the long walls and a large open floor with block stacks and clutter;
//   two-halls  two narrow halls side by side, joined by a door.
// Site ranges: pole spacing 1.8-3.6 m per rack, pole width 0.06-0.15 m per site, side depth
// 1.2-1.4 m, 3-5 beam levels.

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/world.hpp"

namespace semmap::sim {

enum class WorldKind { kNarrow, kMixed, kOpen, kTwoHalls };

// "narrow", "mixed", "open", "two-halls"; nullopt for anything else.
std::optional<WorldKind> world_kind_from_string(const std::string& text);
const char* to_string(WorldKind kind);

struct WorldGeneratorOptions {
  std::uint32_t seed = 0;
  WorldKind kind = WorldKind::kNarrow;
  double route_clearance_m = 0.6;  // the route keeps this from every box (robot half-width + margin)
};

// The same options give the same world. Throws std::logic_error if a drawn world fails its own
// checks (a generator bug, never bad input).
World generate_world(const WorldGeneratorOptions& options);

// The world as a file read_world() reads back to the same world (angles in degrees as the file has them).
std::string world_to_yaml(const World& world);

// Route segments (index of the segment's first point) that pass closer than clearance_m to a box
// of the built world; empty when the route is clear.
std::vector<std::size_t> route_conflicts(const BuiltWorld& world, double clearance_m);

}  // namespace semmap::sim
