# Storage: suggested places for temporary pallet storage (free, clear of structure and of people's paths).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(storage
  SOURCES src/storage_finder.cpp src/reachability.cpp src/robot_paths.cpp src/storage_output.cpp src/storage_render.cpp src/storage_evaluation.cpp
  PUBLIC_LIBS semmap::core semmap::occupancy semmap::flow
  PRIVATE_LIBS opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(semmap_storage SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(storage_tests SOURCES tests/storage_finder_test.cpp tests/reachability_test.cpp tests/storage_output_test.cpp tests/storage_evaluation_test.cpp LIBS semmap::storage)
semmap_add_node(storage SOURCES node/storage_node.cpp node/storage_convert.cpp LIBS semmap_declutter_node semmap::flow_msg)
if(NOT SEMMAP_UNIT_TESTS_ONLY)  # the node is not built there (semmap_add_node)
  semmap_add_test(storage_node_tests SOURCES tests/storage_convert_test.cpp LIBS semmap_storage_node)
endif()
