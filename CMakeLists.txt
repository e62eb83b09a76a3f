cmake_minimum_required(VERSION 3.22)
# C is enabled because PCL's CMake config pulls in VTK, whose MPI target needs it.
project(semmap VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SEMMAP_WERROR "Treat compiler warnings as errors (CI)" OFF)
option(SEMMAP_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SEMMAP_BUILD_TESTS "Build the unit and system tests" ON)
option(SEMMAP_BUILD_BENCH "Build the benchmark programs" ON)
option(SEMMAP_UNIT_TESTS_ONLY "Build only the libraries and unit tests (the sanitizer build)" OFF)
option(SEMMAP_FUZZ "Build the libFuzzer binary semmap_fuzz (clang; scripts/fuzz.sh)" OFF)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  message(STATUS "No CMAKE_BUILD_TYPE given: using RelWithDebInfo (pass -DCMAKE_BUILD_TYPE=Release for the release build)")
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

list(APPEND CMAKE_MODULE_PATH ${CMAKE_SOURCE_DIR}/cmake)
include(SemmapTargets)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(fastcdr REQUIRED)
find_package(fastrtps REQUIRED)
find_package(CLI11 REQUIRED)
find_package(nlohmann_json REQUIRED)
find_package(Threads REQUIRED)

if(SEMMAP_BUILD_TESTS)
  find_package(GTest REQUIRED)
  enable_testing()
  include(GoogleTest)
  # The layering rule that the compiler cannot see: no algorithm library includes DDS.
  add_test(NAME Architecture.AlgorithmLibrariesIncludeNoDds
           COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR}
                   -P ${CMAKE_SOURCE_DIR}/tests/architecture/dds_free_libraries.cmake)
  set_tests_properties(Architecture.AlgorithmLibrariesIncludeNoDds PROPERTIES LABELS unit TIMEOUT 30)
endif()

add_subdirectory(idl)
add_subdirectory(components)
if(SEMMAP_BUILD_TESTS OR SEMMAP_FUZZ)
  add_subdirectory(tests/fuzz)
endif()
if(NOT SEMMAP_UNIT_TESTS_ONLY)
  add_subdirectory(launcher)
  if(SEMMAP_BUILD_TESTS)
    add_subdirectory(tests)
  endif()
  if(SEMMAP_BUILD_BENCH)
    add_subdirectory(bench)
  endif()
endif()
