# Shelves: unsupervised rack and pick-slot detection in the 3D map (seed §3). No DDS.
semmap_add_library(shelves
  SOURCES src/radius_grid.cpp src/shape_classification.cpp src/shelf_detector.cpp
  PUBLIC_LIBS semmap::core semmap::occupancy)

semmap_add_test(shelf_detector_tests SOURCES tests/shelf_detector_test.cpp LIBS semmap::shelves semmap::sim TIMEOUT 300)
