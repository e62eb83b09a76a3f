# Helpers that give every semmap target the same warnings, sanitizer flags and layout.

set(SEMMAP_WARNINGS -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor -Wold-style-cast
    -Woverloaded-virtual -Wimplicit-fallthrough)
# GCC 12 reports -Wrestrict on ordinary std::string concatenation inside libstdc++
# (GCC bug 105329); it is a false positive there, so it is off rather than worked around per line.
if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
  list(APPEND SEMMAP_WARNINGS -Wno-restrict)
endif()

function(semmap_target_defaults target)
  target_compile_options(${target} PRIVATE ${SEMMAP_WARNINGS})
  if(SEMMAP_WERROR)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
  if(SEMMAP_SANITIZE)
    # With GCC the sanitizers' instrumentation defeats its flow analysis, which then reports false
    # -Wmaybe-uninitialized inside libstdc++ (std::regex, std::function); the Release build keeps it.
    target_compile_options(${target} PRIVATE -fsanitize=address,undefined -fno-omit-frame-pointer
                                             -fno-sanitize-recover=undefined)
    if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
      target_compile_options(${target} PRIVATE -Wno-maybe-uninitialized)
    endif()
    target_link_options(${target} PRIVATE -fsanitize=address,undefined)
    # Under AddressSanitizer Eigen stops trusting malloc's alignment and frees by hand; the
    # prebuilt static Ceres was compiled without it. A template both instantiate (the linker keeps
    # one copy) then allocated with plain malloc and freed by hand: a heap-buffer-overflow that is
    # Eigen's, not ours. glibc's and ASan's malloc both return 16-byte aligned memory.
    target_compile_definitions(${target} PRIVATE EIGEN_MALLOC_ALREADY_ALIGNED=1)
  endif()
endfunction()

# semmap_add_library(NAME SOURCES ... [PUBLIC_LIBS ...] [PRIVATE_LIBS ...])
# A component library: headers in include/, sources in src/. Target name semmap_<NAME>.
function(semmap_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;PUBLIC_LIBS;PRIVATE_LIBS" ${ARGN})
  add_library(semmap_${name} ${ARG_SOURCES})
  add_library(semmap::${name} ALIAS semmap_${name})
  target_include_directories(semmap_${name} PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
  target_link_libraries(semmap_${name} PUBLIC ${ARG_PUBLIC_LIBS} PRIVATE ${ARG_PRIVATE_LIBS})
  semmap_target_defaults(semmap_${name})
endfunction()

# semmap_add_node(NAME SOURCES ... [LIBS ...])
# The DDS adapter of component NAME: target semmap_NAME_node, linking semmap::NAME and the runtime.
# Its header (node/NAME_node.hpp) declares the register function the launcher calls.
function(semmap_add_node name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBS" ${ARGN})
  add_library(semmap_${name}_node ${ARG_SOURCES})
  target_include_directories(semmap_${name}_node PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/node)
  target_link_libraries(semmap_${name}_node PUBLIC semmap::${name} semmap::runtime ${ARG_LIBS})
  semmap_target_defaults(semmap_${name}_node)
  if(SEMMAP_UNIT_TESTS_ONLY)
    # Only the launcher and the system tests link a node; the unit-test (sanitizer) build has
    # neither, so it does not spend minutes compiling nodes nothing runs.
    set_target_properties(semmap_${name}_node PROPERTIES EXCLUDE_FROM_ALL ON)
  endif()
endfunction()

# semmap_add_test(NAME SOURCES ... LIBS ... [LABELS ...] [TIMEOUT s] [COST s])
# A GoogleTest executable registered with CTest, one CTest entry per test case.
# COST (rough seconds of its longest case): ctest -j starts higher-cost tests first. A fresh CI
# clone has no timing data from earlier runs, so without it a long case that comes last in the
# list runs alone at the end while the other core idles.
function(semmap_add_test name)
  cmake_parse_arguments(ARG "" "TIMEOUT;COST" "SOURCES;LIBS;LABELS" ${ARGN})
  if(NOT SEMMAP_BUILD_TESTS)
    return()
  endif()
  if(NOT ARG_TIMEOUT)
    set(ARG_TIMEOUT 60)
  endif()
  if(NOT ARG_LABELS)
    set(ARG_LABELS unit)
  endif()
  if(NOT ARG_COST)
    set(ARG_COST 0)
  endif()
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBS} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE SEMMAP_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                             SEMMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")
  semmap_target_defaults(${name})
  gtest_discover_tests(${name} PROPERTIES LABELS "${ARG_LABELS}" TIMEOUT ${ARG_TIMEOUT}
                                          COST ${ARG_COST}
                       DISCOVERY_TIMEOUT 30)
endfunction()
