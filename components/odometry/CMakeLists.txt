# Lidar odometry: scan-to-local-map D2D-NDT with a soft motion prior, keyframes. No DDS.
semmap_add_library(odometry
  SOURCES src/lidar_odometry.cpp src/multi_hypothesis_odometry.cpp
  PUBLIC_LIBS semmap::registration)

semmap_add_test(odometry_tests SOURCES tests/lidar_odometry_test.cpp tests/multi_hypothesis_odometry_test.cpp
  LIBS semmap::odometry semmap::sim TIMEOUT 180 COST 20)

semmap_add_node(odometry SOURCES node/odometry_node.cpp)
