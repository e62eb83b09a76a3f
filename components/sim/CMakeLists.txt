# Sim: the warehouse simulator. Library (world, ray casting, lidar, people, ground truth) + node.
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs imgproc)
semmap_add_library(sim
  SOURCES src/raycaster.cpp src/world_reader.cpp src/world_builder.cpp src/lidar.cpp src/route.cpp src/people.cpp
          src/places.cpp src/simulation.cpp src/outputs.cpp src/simulation_config.cpp src/world_generator.cpp
  PUBLIC_LIBS semmap::core
  PRIVATE_LIBS opencv_core opencv_imgcodecs opencv_imgproc nlohmann_json::nlohmann_json)
target_include_directories(semmap_sim SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})

semmap_add_test(sim_raycaster_tests SOURCES tests/raycaster_test.cpp LIBS semmap::sim)
semmap_add_test(sim_world_generator_tests SOURCES tests/world_generator_test.cpp LIBS semmap::sim)
semmap_add_test(sim_tests SOURCES tests/world_test.cpp tests/simulation_test.cpp tests/people_test.cpp tests/truth_layers_test.cpp
  LIBS semmap::sim)

semmap_add_node(sim SOURCES node/sim_node.cpp)
