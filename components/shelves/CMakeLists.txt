# Shelves: racks and pick-slots found without supervision, and their evaluation against ground truth.
semmap_add_library(shelves SOURCES src/slot_evaluation.cpp PUBLIC_LIBS semmap::core)

semmap_add_test(shelves_tests SOURCES tests/slot_evaluation_test.cpp LIBS semmap::shelves)
