# Benchmark programs (not tests): each prints semmap's figures beside a peer's from the same run.
# Results and the commands that produced them are in docs/performance.md.
add_executable(dds_bench dds_bench.cpp)
target_link_libraries(dds_bench PRIVATE semmap::runtime)
target_compile_definitions(dds_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(dds_bench)
