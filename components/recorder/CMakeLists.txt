# Recorder: writes topics to disk. Library (options, logs) + node (DDS adapter).
semmap_add_library(recorder
  SOURCES src/recorder_options.cpp src/cloud_log.cpp src/text_log.cpp
  PUBLIC_LIBS semmap::core)

semmap_add_node(recorder SOURCES node/recorder_node.cpp)

semmap_add_test(recorder_tests SOURCES tests/recorder_test.cpp LIBS semmap::recorder)
