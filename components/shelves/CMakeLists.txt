# Shelves: racks and pick-slots found without supervision, and their evaluation against ground truth.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(shelves
  SOURCES src/slot_evaluation.cpp src/slot_edits.cpp src/radius_grid.cpp src/shape_classification.cpp
          src/pole_detection.cpp src/bay_lattice.cpp src/band_cells.cpp src/face_evidence.cpp src/pole_directions.cpp src/shelf_detector.cpp src/shelves_render.cpp
  PUBLIC_LIBS semmap::core semmap::occupancy
  PRIVATE_LIBS opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(semmap_shelves SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(shelves_tests SOURCES tests/slot_evaluation_test.cpp tests/bay_lattice_test.cpp tests/slot_edits_test.cpp
  tests/site_profile_test.cpp tests/shelf_detector_synthetic_test.cpp LIBS semmap::shelves)
# Detection on the simulated warehouses (whole routes at 2.5 Hz: ~10 s each; not in the sanitizer run).
semmap_add_test(shelf_detector_tests SOURCES tests/shelf_detector_test.cpp LIBS semmap::shelves semmap::sim
  LABELS system TIMEOUT 600 COST 20)
semmap_add_node(shelves SOURCES node/shelves_node.cpp)
