# Fleet alignment: robots that do not start in a common frame, aligned by inter-robot loop
# closures (descriptor candidates, D2D registration, consistency clustering, one joint pose graph).
# No DDS: the fleet_map node calls it.
semmap_add_library(fleet_align
  SOURCES src/frame_hypotheses.cpp src/joint_graph.cpp src/fleet_aligner.cpp src/session_aligner.cpp
  PUBLIC_LIBS semmap::core semmap::registration semmap::pose_graph semmap::places)

semmap_add_test(fleet_align_tests SOURCES tests/frame_hypotheses_test.cpp tests/joint_graph_test.cpp tests/fleet_aligner_test.cpp tests/session_aligner_test.cpp
  LIBS semmap::fleet_align semmap::sim TIMEOUT 300 COST 60)
