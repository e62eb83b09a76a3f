# Shelves: racks and pick-slots found without supervision, and their evaluation against ground truth.
semmap_add_library(shelves
  SOURCES src/slot_evaluation.cpp src/radius_grid.cpp src/shape_classification.cpp src/shelf_detector.cpp
  PUBLIC_LIBS semmap::core semmap::occupancy)

semmap_add_test(shelves_tests SOURCES tests/slot_evaluation_test.cpp LIBS semmap::shelves)
# Detection on simulated warehouses: slow (full routes), not yet meeting its target (WIP).
semmap_add_test(shelf_detector_tests SOURCES tests/shelf_detector_test.cpp LIBS semmap::shelves semmap::sim TIMEOUT 900)
