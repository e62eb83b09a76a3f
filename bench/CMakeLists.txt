# Benchmark programs (not tests): each prints semmap's figures beside a peer's from the same run.
# Results and the commands that produced them are in docs/performance.md.
add_executable(dds_bench dds_bench.cpp)
target_link_libraries(dds_bench PRIVATE semmap::runtime)
target_compile_definitions(dds_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(dds_bench)

# File loading beside PCL's readers (PCL is used by benchmarks and, later, few algorithm files).
find_package(PCL REQUIRED COMPONENTS common io)
add_executable(io_bench io_bench.cpp)
target_link_libraries(io_bench PRIVATE semmap::core ${PCL_LIBRARIES})
target_include_directories(io_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(io_bench PRIVATE ${PCL_DEFINITIONS})
semmap_target_defaults(io_bench)

# Ray casting of one lidar scan in a coop-like warehouse.
add_executable(raycast_bench raycast_bench.cpp)
target_link_libraries(raycast_bench PRIVATE semmap::sim)
target_compile_definitions(raycast_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(raycast_bench)

# D2D-NDT registration beside PCL's NormalDistributionsTransform on the real scan pairs.
find_package(PCL REQUIRED COMPONENTS common io registration filters)
add_executable(registration_bench registration_bench.cpp)
target_link_libraries(registration_bench PRIVATE semmap::registration ${PCL_LIBRARIES})
target_include_directories(registration_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(registration_bench PRIVATE ${PCL_DEFINITIONS} SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(registration_bench)

# Pose-graph optimisation on the g2o benchmarks against their published optima.
add_executable(pose_graph_bench pose_graph_bench.cpp)
target_link_libraries(pose_graph_bench PRIVATE semmap::pose_graph)
target_compile_definitions(pose_graph_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(pose_graph_bench)

# 2D laser mapping (CARMEN logs) beside PCL's 2D ICP scan-to-scan odometry.
add_executable(laser2d_bench laser2d_bench.cpp)
target_link_libraries(laser2d_bench PRIVATE semmap::mapping ${PCL_LIBRARIES})
target_include_directories(laser2d_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(laser2d_bench PRIVATE ${PCL_DEFINITIONS} SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(laser2d_bench)
target_compile_options(laser2d_bench PRIVATE -Wno-array-bounds)  # GCC 12 false positive inside PCL's ICP SVD

# The 2D mapping's robustness suite: the shared CARMEN logs with broken stamps, dropped scans and
# no-return beams, each against its clean run.
add_executable(laser2d_robustness_bench laser2d_robustness_bench.cpp)
target_link_libraries(laser2d_robustness_bench PRIVATE semmap::mapping)
target_compile_definitions(laser2d_robustness_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(laser2d_robustness_bench)

# Lidar odometry on one core beside PCL's NDT as scan-to-scan odometry, and mapping with and
# without loop closure, on the simulated warehouses.
add_executable(mapping_bench mapping_bench.cpp)
target_link_libraries(mapping_bench PRIVATE semmap::mapping semmap::sim ${PCL_LIBRARIES})
target_include_directories(mapping_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(mapping_bench PRIVATE ${PCL_DEFINITIONS} SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(mapping_bench)

# 3D occupancy: VoxelOccupancyMap::insert_scan beside OctoMap's OcTree::insertPointCloud on the same
# simulated keyframes at the same resolutions, one core.
find_package(octomap REQUIRED)
add_executable(occupancy_bench occupancy_bench.cpp)
target_link_libraries(occupancy_bench PRIVATE semmap::occupancy semmap::sim CLI11::CLI11 ${OCTOMAP_LIBRARIES})
target_include_directories(occupancy_bench SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_compile_definitions(occupancy_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                                   OCTOMAP_VERSION_STRING="${OCTOMAP_VERSION}")
semmap_target_defaults(occupancy_bench)

# Shelf detection on a 10-million-point map; PCL's k-d tree + covariance beside the local-shape step.
find_package(PCL REQUIRED COMPONENTS common kdtree)
add_executable(shelves_bench shelves_bench.cpp)
target_link_libraries(shelves_bench PRIVATE semmap::shelves semmap::sim CLI11::CLI11 ${PCL_LIBRARIES})
target_include_directories(shelves_bench SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_compile_definitions(shelves_bench PRIVATE ${PCL_DEFINITIONS} SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(shelves_bench)

# ROSE decluttering on the Arla and Willow Garage maps, FFTW's forward DFT beside OpenCV's.
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFTW3F REQUIRED IMPORTED_TARGET fftw3f)
find_package(OpenCV REQUIRED COMPONENTS core)
add_executable(declutter_bench declutter_bench.cpp)
target_link_libraries(declutter_bench PRIVATE semmap::declutter CLI11::CLI11 PkgConfig::FFTW3F opencv_core)
target_include_directories(declutter_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(declutter_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(declutter_bench)

# ROSE on the shared furnished floor plans, the original Python ROSE beside it (bench/peers/rose_original.py).
find_package(OpenCV REQUIRED COMPONENTS core imgcodecs)
add_executable(declutter_plans_bench declutter_plans_bench.cpp)
target_link_libraries(declutter_plans_bench PRIVATE semmap::declutter CLI11::CLI11 opencv_core opencv_imgcodecs)
target_include_directories(declutter_plans_bench SYSTEM PRIVATE ${OpenCV_INCLUDE_DIRS})
target_compile_definitions(declutter_plans_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(declutter_plans_bench)
# CLiFF-map of THÖR1 beside the reference implementation's map of it.
add_executable(flow_bench flow_bench.cpp)
target_link_libraries(flow_bench PRIVATE semmap::flow CLI11::CLI11)
target_compile_definitions(flow_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(flow_bench)

# Place categorisation: NDT-histogram descriptors per scan and hierarchical k-means++ over 5,000.
add_executable(places_bench places_bench.cpp)
target_link_libraries(places_bench PRIVATE semmap::places)
semmap_target_defaults(places_bench)
add_executable(places_family_bench places_family_bench.cpp)
target_link_libraries(places_family_bench PRIVATE semmap::places)
semmap_target_defaults(places_family_bench)

# Serialized bytes per robot on the fleet's input topics (bench/fleet_f1.sh runs it).
add_executable(fleet_wire_bench fleet_wire_bench.cpp)
target_link_libraries(fleet_wire_bench PRIVATE semmap::runtime CLI11::CLI11)
semmap_target_defaults(fleet_wire_bench)

# DDS Security's cost on a map message: OccupancyGrid round trips with and without the builtin plugins.
add_executable(security_bench security_bench.cpp)
target_link_libraries(security_bench PRIVATE semmap::runtime)
target_compile_definitions(security_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(security_bench)

# Inter-robot alignment of two simulated robots mapped from their own starts (no common frame).
add_executable(fleet_align_bench fleet_align_bench.cpp)
target_link_libraries(fleet_align_bench PRIVATE semmap::fleet_align semmap::mapping semmap::sim)
target_compile_definitions(fleet_align_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(fleet_align_bench)

# Lidar odometry on one core on every shipped and evaluation world, beside KISS-ICP (optional peer).
# The peer is built from a KISS-ICP source tree and Sophus headers given at configure time
# (bench/peers/kiss_icp.sh says how to get and build it): without them the bench runs semmap
# only and says how to enable the peer. CI and new users do not need it.
set(SEMMAP_KISS_ICP_SOURCE "" CACHE PATH "KISS-ICP source tree (contains cpp/kiss_icp) for odometry_bench's peer")
set(SEMMAP_SOPHUS_INCLUDE_DIR "" CACHE PATH "Sophus header root (contains sophus/se3.hpp) for the KISS-ICP peer")
add_executable(odometry_bench odometry_bench.cpp)
target_link_libraries(odometry_bench PRIVATE semmap::mapping semmap::sim)
target_compile_definitions(odometry_bench PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
semmap_target_defaults(odometry_bench)
if(SEMMAP_KISS_ICP_SOURCE)
  set(_kiss_dir "${SEMMAP_KISS_ICP_SOURCE}/cpp/kiss_icp")
  find_package(TBB QUIET)
  find_package(tsl-robin-map QUIET)
  if(NOT EXISTS "${_kiss_dir}/pipeline/KissICP.cpp")
    message(FATAL_ERROR "SEMMAP_KISS_ICP_SOURCE=${SEMMAP_KISS_ICP_SOURCE} has no cpp/kiss_icp/pipeline/KissICP.cpp")
  elseif(NOT EXISTS "${SEMMAP_SOPHUS_INCLUDE_DIR}/sophus/se3.hpp")
    message(FATAL_ERROR "the KISS-ICP peer needs SEMMAP_SOPHUS_INCLUDE_DIR (a Sophus tree with sophus/se3.hpp)")
  elseif(NOT TARGET TBB::tbb OR NOT TARGET tsl::robin_map)
    message(FATAL_ERROR "the KISS-ICP peer needs libtbb-dev and robin-map-dev (apt-get install libtbb-dev robin-map-dev)")
  endif()
  # The peer's own sources, compiled as it ships them (C++17, no semmap warnings on them).
  add_library(kiss_icp_peer STATIC
    ${_kiss_dir}/core/Preprocessing.cpp ${_kiss_dir}/core/Registration.cpp ${_kiss_dir}/core/Threshold.cpp
    ${_kiss_dir}/core/VoxelHashMap.cpp ${_kiss_dir}/core/VoxelUtils.cpp ${_kiss_dir}/pipeline/KissICP.cpp)
  target_include_directories(kiss_icp_peer SYSTEM PUBLIC "${SEMMAP_KISS_ICP_SOURCE}/cpp" "${SEMMAP_SOPHUS_INCLUDE_DIR}")
  target_compile_definitions(kiss_icp_peer PUBLIC SOPHUS_USE_BASIC_LOGGING=1)
  target_link_libraries(kiss_icp_peer PUBLIC Eigen3::Eigen TBB::tbb tsl::robin_map)
  target_link_libraries(odometry_bench PRIVATE kiss_icp_peer)
  target_compile_definitions(odometry_bench PRIVATE SEMMAP_WITH_KISS_ICP=1)
  message(STATUS "odometry_bench: KISS-ICP peer from ${SEMMAP_KISS_ICP_SOURCE}")
else()
  message(STATUS "odometry_bench: KISS-ICP peer skipped (configure with -DSEMMAP_KISS_ICP_SOURCE=DIR "
                 "-DSEMMAP_SOPHUS_INCLUDE_DIR=DIR; bench/peers/kiss_icp.sh)")
endif()
