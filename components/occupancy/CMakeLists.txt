# Occupancy: raytraced 3D voxel log-odds map, floor estimate, the 2D navigation map of a height
# band, rebuilt when the pose graph moves keyframes. No DDS.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(occupancy
  SOURCES src/voxel_occupancy.cpp src/ground_plane.cpp src/band_projection.cpp src/occupancy_mapper.cpp
          src/occupancy_render.cpp src/map_comparison.cpp src/keyframe_pairing.cpp
  PUBLIC_LIBS semmap::core
  PRIVATE_LIBS opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(semmap_occupancy SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(occupancy_tests
  SOURCES tests/voxel_occupancy_test.cpp tests/ground_plane_test.cpp tests/occupancy_mapper_test.cpp tests/keyframe_pairing_test.cpp
  LIBS semmap::occupancy semmap::sim TIMEOUT 300 COST 30)
semmap_add_node(occupancy SOURCES node/occupancy_node.cpp)
