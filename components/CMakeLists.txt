# One library per component; nodes (DDS adapters) link their library with the runtime.
add_subdirectory(core)
add_subdirectory(runtime)
add_subdirectory(player)
add_subdirectory(recorder)
add_subdirectory(sim)
add_subdirectory(registration)
add_subdirectory(pose_graph)
add_subdirectory(odometry)
