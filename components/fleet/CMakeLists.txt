# Fleet: several robots' keyframes, pose graphs and people in one fleet frame (docs/fleet.md).
semmap_add_library(fleet
  SOURCES src/fleet_options.cpp src/fleet_ids.cpp src/frame_table.cpp src/fleet_map.cpp src/fleet_params.cpp src/people_merger.cpp
  PUBLIC_LIBS semmap::core)

semmap_add_test(fleet_tests SOURCES tests/fleet_map_test.cpp tests/fleet_params_test.cpp tests/people_merger_test.cpp LIBS semmap::fleet)
semmap_add_node(fleet SOURCES node/fleet_node.cpp LIBS semmap::fleet_align)
