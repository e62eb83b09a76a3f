# semmap-launch (the launcher) and semmap (the offline tools).
add_library(semmap_launcher_lib STATIC
  src/launch_config.cpp src/child_process.cpp src/launcher.cpp src/builtin_components.cpp)
target_include_directories(semmap_launcher_lib PUBLIC src)
target_link_libraries(semmap_launcher_lib PUBLIC semmap::runtime semmap_player_node semmap_recorder_node semmap_sim_node
  semmap_odometry_node semmap_pose_graph_node semmap_occupancy_node semmap_shelves_node semmap_declutter_node
  semmap_flow_node semmap_storage_node semmap_places_node semmap_report_node semmap_fleet_node)
semmap_target_defaults(semmap_launcher_lib)

add_executable(semmap-launch src/launch_main.cpp)
target_link_libraries(semmap-launch PRIVATE semmap_launcher_lib CLI11::CLI11)
semmap_target_defaults(semmap-launch)

# One file per subcommand under src/tools/.
add_executable(semmap src/semmap_main.cpp
  src/tools/synth_scans.cpp src/tools/info.cpp src/tools/simulate.cpp src/tools/map.cpp
  src/tools/register.cpp src/tools/optimize.cpp src/tools/occupancy.cpp src/tools/shelves.cpp src/tools/eval_shelves.cpp src/tools/eval_trajectory.cpp
  src/tools/eval_storage.cpp src/tools/declutter.cpp src/tools/eval_declutter.cpp src/tools/flow.cpp src/tools/storage.cpp src/tools/places.cpp
  src/tools/generate_world.cpp)
target_include_directories(semmap PRIVATE src)
target_link_libraries(semmap PRIVATE semmap::core semmap::sim semmap::registration semmap::pose_graph semmap::mapping semmap::occupancy semmap::shelves semmap::storage semmap::places semmap::declutter CLI11::CLI11
  semmap::flow
  nlohmann_json::nlohmann_json)
semmap_target_defaults(semmap)

semmap_add_test(launcher_tests SOURCES tests/launch_config_test.cpp LIBS semmap_launcher_lib)
