# Recorder: writes topics to disk. Library (options, logs) + node (DDS adapter).
semmap_add_library(recorder
  SOURCES src/recorder_options.cpp src/cloud_log.cpp
  PUBLIC_LIBS semmap::core)

add_library(semmap_recorder_node node/recorder_node.cpp)
target_include_directories(semmap_recorder_node PUBLIC node)
target_link_libraries(semmap_recorder_node PUBLIC semmap::recorder semmap::runtime)
semmap_target_defaults(semmap_recorder_node)

semmap_add_test(recorder_tests SOURCES tests/recorder_test.cpp LIBS semmap::recorder)
