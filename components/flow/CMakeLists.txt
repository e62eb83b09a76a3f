# Flow: CLiFF-maps of people's motion (seed §5), and the tracker that turns detections into tracks.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(flow
  SOURCES src/cliff_options.cpp src/cliff_map_csv.cpp src/semi_wrapped_mixture.cpp src/build_cliff_map.cpp
          src/cliff_render.cpp src/detection_tracker.cpp src/track_detections.cpp
  PUBLIC_LIBS semmap::core
  PRIVATE_LIBS opencv_core opencv_imgcodecs opencv_imgproc)
target_include_directories(semmap_flow SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(flow_tests SOURCES tests/cliff_map_csv_test.cpp tests/build_cliff_map_test.cpp
  tests/detection_tracker_test.cpp tests/track_detections_test.cpp LIBS semmap::flow
  TIMEOUT 180 COST 4)  # the two-way corridor case: 3.4 s in Release, several times that under the sanitizers
# CliffMap <-> msg::FlowMap, apart from the node so that readers of semmap/flow (storage) link it alone.
add_library(semmap_flow_msg node/flow_convert.cpp)
add_library(semmap::flow_msg ALIAS semmap_flow_msg)
target_include_directories(semmap_flow_msg PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
target_link_libraries(semmap_flow_msg PUBLIC semmap::flow semmap::idl)
semmap_target_defaults(semmap_flow_msg)
semmap_add_test(flow_convert_tests SOURCES tests/flow_convert_test.cpp LIBS semmap::flow_msg)
semmap_add_node(flow SOURCES node/flow_node.cpp LIBS semmap::flow_msg)
