# Core: geometry types, file formats, strict configuration. No DDS, no PCL.
semmap_add_library(core
  SOURCES src/config.cpp src/pcd.cpp src/lzf.cpp src/kitti.cpp src/tum.cpp src/synthetic_scans.cpp src/checksum.cpp
  PUBLIC_LIBS Eigen3::Eigen yaml-cpp)
set_target_properties(semmap_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

semmap_add_test(core_tests
  SOURCES tests/config_test.cpp tests/pcd_test.cpp tests/tum_kitti_test.cpp tests/synthetic_scans_test.cpp tests/checksum_test.cpp
  LIBS semmap::core)
