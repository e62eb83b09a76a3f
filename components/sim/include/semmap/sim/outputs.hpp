#pragma once
// What `semmap simulate` writes: the ground truth of a world and the recorded run.
// Layout and formats: docs/formats.md, section "Simulator output".

#include <functional>
#include <string>

#include "semmap/core/occupancy_grid.hpp"
#include "semmap/sim/ground_truth.hpp"
#include "semmap/sim/simulation.hpp"

namespace semmap::sim {

// Which static boxes a true map is of. Structure is what a warehouse is built of: walls, rack poles
// and beams, and structures of kind wall. Rack goods are the pallets stored on the racks (they come
// and go, inside the racks' footprints). Clutter is what stands on the floor for a while:
// structures of kind clutter, floor_pallet, truck, conveyor and wrapper. Pole-like structures
// (columns, machine legs, signs) are in no layer: ROSE may keep or drop them and both are right.
enum class TrueLayer { kAll, kStructure, kRackGoods, kClutter };

// The true 2D map: free inside the halls, occupied where a static box of the layer reaches into
// the height band (h_min_m, h_max_m), unknown outside every hall.
OccupancyGrid true_occupancy(const BuiltWorld& world, double resolution_m = 0.05, double h_min_m = 0.1,
                             double h_max_m = 2.0, TrueLayer layer = TrueLayer::kAll);

// Whether box i of world.boxes belongs to the layer.
bool in_layer(const BuiltWorld& world, std::size_t box_index, TrueLayer layer);

// ground_truth/: pick_slots.json (semmap::pick_slots_json, the format detection writes too),
// racks.json, poles.csv, map.yaml + map.pgm, structure.yaml, rack_goods.yaml and clutter.yaml
// (+ .pgm: the layers, same geometry as map.yaml), people_flows.json, world.png.
void write_ground_truth(const BuiltWorld& world, const std::string& directory);

// A picture of the world from above: walls and clutter, racks, pick-slots (green: production,
// orange: not in production), poles, and the route.
void write_world_png(const BuiltWorld& world, const std::string& path, double pixels_per_m = 10.0);

struct SimulationRunSummary {
  std::size_t steps = 0;
  std::size_t scans = 0;
  std::size_t points = 0;
  std::size_t detections = 0;
};

// Runs the simulation and writes every robot's scans (PCD, sensor frame), poses and odometry
// (TUM), place labels, people tracks and detections under `directory`. `progress` is called
// after every step with (step, steps).
SimulationRunSummary write_simulation_run(Simulation& simulation, const std::string& directory,
                                          const std::function<void(std::size_t, std::size_t)>& progress);

}  // namespace semmap::sim
