# Pose graph: Ceres optimisation of SE(2) / SE(3) graphs, initialisation, the SE-Sync objective,
# and the incremental keyframe graph with loop closure.
find_package(Ceres REQUIRED)
semmap_add_library(pose_graph
  SOURCES src/pose_graph_optimizer.cpp src/se_sync_cost.cpp src/initialization.cpp src/keyframe_graph.cpp
  PUBLIC_LIBS semmap::core semmap::registration
  PRIVATE_LIBS Ceres::ceres)

semmap_add_test(pose_graph_tests SOURCES tests/pose_graph_test.cpp tests/keyframe_graph_test.cpp LIBS semmap::pose_graph TIMEOUT 300 COST 40)

semmap_add_node(pose_graph SOURCES node/pose_graph_node.cpp)
