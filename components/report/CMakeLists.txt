# Report: a semantic map's end-of-run summary, images and scores against the simulator's truth.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(report
  SOURCES src/truth_scores.cpp src/report_outputs.cpp
  PUBLIC_LIBS semmap::core semmap::occupancy semmap::flow semmap::storage semmap::shelves semmap::declutter semmap::sim
    semmap::places
  PRIVATE_LIBS nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(semmap_report SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(report_tests SOURCES tests/report_test.cpp LIBS semmap::report nlohmann_json::nlohmann_json)
semmap_add_node(report SOURCES node/report_node.cpp LIBS semmap_declutter_node semmap_storage_node semmap::flow_msg semmap::mapping)
