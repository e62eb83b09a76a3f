# Recorder: writes topics to disk. Library (options, logs) + node (DDS adapter).
semmap_add_library(recorder
  SOURCES src/recorder_options.cpp src/cloud_log.cpp src/text_log.cpp src/recording_folder.cpp
  PUBLIC_LIBS semmap::core)

# The decluttered grid and the flow map through their own conversions; storage.json-like output with nlohmann.
semmap_add_node(recorder SOURCES node/recorder_node.cpp
  LIBS semmap_declutter_node semmap::flow_msg nlohmann_json::nlohmann_json)

semmap_add_test(recorder_tests SOURCES tests/recorder_test.cpp tests/recording_folder_test.cpp LIBS semmap::recorder)
