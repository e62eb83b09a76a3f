# Places: unsupervised place categorisation of single scans (NDT histograms + hierarchical k-means++).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(places
  SOURCES src/ndt_histogram.cpp src/openness.cpp src/place_descriptor.cpp src/place_hierarchy.cpp src/place_labels.cpp src/rand_index.cpp src/places_output.cpp
  PUBLIC_LIBS semmap::core
  PRIVATE_LIBS semmap::registration nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(semmap_places SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(places_tests SOURCES tests/ndt_histogram_test.cpp tests/openness_test.cpp tests/place_labels_test.cpp tests/place_hierarchy_test.cpp tests/rand_index_test.cpp
  tests/places_output_test.cpp LIBS semmap::places)
if(TARGET places_tests)
  target_include_directories(places_tests SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
  target_link_libraries(places_tests PRIVATE opencv_imgcodecs nlohmann_json::nlohmann_json)
endif()
semmap_add_node(places SOURCES node/places_node.cpp)
