# Registration: NDT grids and D2D-NDT with an optional soft prior (D2D-NDT-SC). No DDS, no PCL.
semmap_add_library(registration
  SOURCES src/ndt_grid.cpp src/d2d_registration.cpp src/correlative_2d.cpp src/floor_height.cpp
  PUBLIC_LIBS semmap::core)

semmap_add_test(registration_tests SOURCES tests/registration_test.cpp tests/correlative_2d_test.cpp tests/floor_height_test.cpp LIBS semmap::registration TIMEOUT 120)
