# Core: geometry types, file formats, strict configuration. No DDS, no PCL.
find_package(ZLIB REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)

semmap_add_library(core
  SOURCES src/config.cpp src/pcd.cpp src/lzf.cpp src/kitti.cpp src/tum.cpp src/synthetic_scans.cpp
          src/checksum.cpp src/ply.cpp src/g2o.cpp src/carmen.cpp src/people_tracks.cpp src/people_detections.cpp src/map_server.cpp src/map_image.cpp
          src/geojson.cpp src/mapped_file.cpp src/cloud_filters.cpp src/map_keyframes.cpp
          src/pick_slots.cpp src/resource_limits.cpp src/bounded_file.cpp src/robot_id.cpp src/output_guard.cpp
  PUBLIC_LIBS Eigen3::Eigen yaml-cpp
  PRIVATE_LIBS ZLIB::ZLIB opencv_core opencv_imgcodecs nlohmann_json::nlohmann_json)
target_include_directories(semmap_core SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
set_target_properties(semmap_core PROPERTIES POSITION_INDEPENDENT_CODE ON)

semmap_add_test(core_tests
  SOURCES tests/config_test.cpp tests/pcd_test.cpp tests/tum_kitti_test.cpp tests/synthetic_scans_test.cpp
          tests/checksum_test.cpp tests/ply_test.cpp tests/cloud_filters_test.cpp
          tests/pick_slots_test.cpp tests/output_guard_test.cpp tests/flat_index_map_test.cpp
  LIBS semmap::core)
# One test program per format family, so they can be worked on and run apart.
semmap_add_test(core_g2o_tests SOURCES tests/g2o_test.cpp LIBS semmap::core)
semmap_add_test(core_laser_people_tests SOURCES tests/carmen_test.cpp tests/people_tracks_test.cpp tests/people_detections_test.cpp
  LIBS semmap::core)
# Hostile files (issue 18): non-regular and oversized files, claimed counts, bombs; peak RSS.
semmap_add_test(core_hostile_files_tests SOURCES tests/hostile_files_test.cpp LIBS semmap::core ZLIB::ZLIB)
semmap_add_test(core_map_tests SOURCES tests/map_server_test.cpp tests/occupancy_grid_test.cpp tests/geojson_test.cpp LIBS semmap::core)
