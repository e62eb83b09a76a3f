# Player: plays a scan sequence. Library (sources, options) + node (DDS adapter).
semmap_add_library(player
  SOURCES src/player_options.cpp src/scan_source.cpp
  PUBLIC_LIBS semmap::core)

semmap_add_node(player SOURCES node/player_node.cpp)

semmap_add_test(player_tests SOURCES tests/player_test.cpp LIBS semmap::player)
