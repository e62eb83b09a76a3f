#include "builtin_components.hpp"

#include "odometry_node.hpp"
#include "player_node.hpp"
#include "occupancy_node.hpp"
#include "pose_graph_node.hpp"
#include "recorder_node.hpp"
#include "shelves_node.hpp"
#include "declutter_node.hpp"
#include "flow_node.hpp"
#include "storage_node.hpp"
#include "places_node.hpp"
#include "report_node.hpp"
#include "sim_node.hpp"
#include "fleet_node.hpp"

namespace semmap::launcher {

runtime::ComponentRegistry builtin_components() {
  runtime::ComponentRegistry registry;
  player::register_player_component(registry);
  recorder::register_recorder_component(registry);
  sim::register_sim_component(registry);
  odometry::register_odometry_component(registry);
  pose_graph::register_pose_graph_component(registry);
  occupancy::register_occupancy_component(registry);
  shelves::register_shelves_component(registry);
  declutter::register_declutter_component(registry);
  flow::register_flow_component(registry);
  storage::register_storage_component(registry);
  places::register_places_component(registry);
  report::register_report_component(registry);
  fleet::register_fleet_map_component(registry);
  return registry;
}

}  // namespace semmap::launcher
