# Player: plays a scan sequence. Library (sources, options) + node (DDS adapter).
semmap_add_library(player
  SOURCES src/player_options.cpp src/scan_source.cpp
  PUBLIC_LIBS semmap::core)

add_library(semmap_player_node node/player_node.cpp)
target_include_directories(semmap_player_node PUBLIC node)
target_link_libraries(semmap_player_node PUBLIC semmap::player semmap::runtime)
semmap_target_defaults(semmap_player_node)

semmap_add_test(player_tests SOURCES tests/player_test.cpp LIBS semmap::player)
