# Declutter: ROSE (Kucner et al.) dominant directions and clutter removal on occupancy grids. No DDS.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(declutter
  SOURCES src/rose_options.cpp src/gaussian_mixture.cpp src/orientation_peaks.cpp src/declutter.cpp
          src/declutter_outputs.cpp src/declutter_evaluation.cpp
  PUBLIC_LIBS semmap::core semmap::occupancy
  PRIVATE_LIBS opencv_core opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
target_include_directories(semmap_declutter SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(declutter_tests
  SOURCES tests/declutter_synthetic_test.cpp tests/gaussian_mixture_test.cpp tests/orientation_peaks_test.cpp
          tests/declutter_real_map_test.cpp tests/declutter_evaluation_test.cpp
  LIBS semmap::declutter)
semmap_add_node(declutter SOURCES node/declutter_node.cpp node/declutter_convert.cpp)
if(NOT SEMMAP_UNIT_TESTS_ONLY)  # the node is not built there (semmap_add_node)
  semmap_add_test(declutter_node_tests SOURCES tests/declutter_convert_test.cpp LIBS semmap_declutter_node)
endif()
