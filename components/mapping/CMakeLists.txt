# Offline mapping: scan sources (PCD directory, CARMEN, KITTI), odometry + keyframe graph run back
# to back, trajectory metrics (ATE, RPE) and the map image. No DDS.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(mapping
  SOURCES src/scan_sources.cpp src/offline_mapper.cpp src/trajectory_metrics.cpp src/map_render.cpp
  PUBLIC_LIBS semmap::odometry semmap::pose_graph
  PRIVATE_LIBS opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(semmap_mapping SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(mapping_tests SOURCES tests/offline_mapper_options_test.cpp tests/trajectory_metrics_test.cpp tests/scan_sources_test.cpp
  LIBS semmap::mapping semmap::sim)
# A whole simulated warehouse mapped offline (10 s in Release, 92 s under the sanitizers): with the
# system tests, not in the sanitizer run, whose longest case it was.
semmap_add_test(mapping_warehouse_tests SOURCES tests/offline_mapper_test.cpp
  LIBS semmap::mapping semmap::sim LABELS system TIMEOUT 300 COST 10)
