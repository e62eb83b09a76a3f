# System tests: real semmap-launch processes over real Fast DDS, each test on a domain of its own.
add_library(semmap_test_harness STATIC process_harness.cpp)
target_compile_definitions(semmap_test_harness PUBLIC SEMMAP_BINARY_DIR="${CMAKE_BINARY_DIR}")
semmap_target_defaults(semmap_test_harness)

semmap_add_test(system_tests
  SOURCES system_test.cpp bad_input_test.cpp local_only_test.cpp offline_tools_test.cpp mapping_system_test.cpp occupancy_tool_test.cpp
          shelves_tool_test.cpp declutter_tool_test.cpp flow_tool_test.cpp storage_tool_test.cpp eval_trajectory_tool_test.cpp
  LIBS semmap_test_harness semmap::core semmap::sim semmap::mapping semmap::flow nlohmann_json::nlohmann_json
  LABELS system
  TIMEOUT 180
  COST 15)  # mapping_system_test takes ~15 s: start it early (unit-test costs are sanitizer times)
# The tests start the launcher binary; make sure it is built first.
if(TARGET system_tests)
  add_dependencies(system_tests semmap-launch semmap)
endif()

# A foreign participant's samples against a real launcher (docs/security.md).
semmap_add_test(hostile_dds_tests SOURCES hostile_dds_test.cpp
  LIBS semmap_test_harness semmap::runtime LABELS system TIMEOUT 120)
if(TARGET hostile_dds_tests)
  add_dependencies(hostile_dds_tests semmap-launch)
endif()

# semmap places: the tool, and the component under the launcher.
semmap_add_test(places_tool_tests SOURCES places_tool_test.cpp places_system_test.cpp
  LIBS semmap_test_harness semmap::core nlohmann_json::nlohmann_json LABELS system TIMEOUT 120)
if(TARGET places_tool_tests)
  add_dependencies(places_tool_tests semmap semmap-launch)
endif()

# Several hosts on this machine (network namespaces; needs root, skipped otherwise).
semmap_add_test(multihost_tests SOURCES multihost_test.cpp
  LIBS semmap_test_harness semmap::core LABELS system TIMEOUT 180 COST 20)
if(TARGET multihost_tests)
  add_dependencies(multihost_tests semmap-launch)
endif()

# The fleet map: two simulated robots and the fleet under the launcher.
semmap_add_test(fleet_system_tests SOURCES fleet_system_test.cpp fleet_rejoin_test.cpp fleet_align_system_test.cpp
  LIBS semmap_test_harness semmap::core LABELS system TIMEOUT 180 COST 60)
if(TARGET fleet_system_tests)
  add_dependencies(fleet_system_tests semmap-launch)
endif()

# DDS Security: credentials from scripts/make_security.sh, probes that write and read the map topic
# with and without them.
if(SEMMAP_BUILD_TESTS)
  add_executable(semmap_dds_probe dds_probe.cpp)
  target_link_libraries(semmap_dds_probe PRIVATE semmap::runtime CLI11::CLI11)
  semmap_target_defaults(semmap_dds_probe)
endif()
semmap_add_test(security_tests SOURCES security_test.cpp
  LIBS semmap_test_harness LABELS system TIMEOUT 120 COST 20)
if(TARGET security_tests)
  add_dependencies(security_tests semmap_dds_probe semmap-launch)
endif()

# Interoperability with a second DDS implementation: a Cyclone DDS client reads semmap's maps.
# Optional at configure time (Debian cyclonedds-dev + cyclonedds-tools; scripts/setup.sh installs
# them, so CI runs it); without it the test is built and reports itself skipped.
find_package(CycloneDDS CONFIG QUIET)
find_program(SEMMAP_IDLC idlc)
if(CycloneDDS_FOUND AND SEMMAP_IDLC)
  add_subdirectory(interop)
else()
  message(STATUS "Cyclone DDS (cyclonedds-dev, cyclonedds-tools) not found: the interoperability test will skip")
endif()
semmap_add_test(interop_cyclone_tests SOURCES interop_cyclone_test.cpp
  LIBS semmap_test_harness semmap::core nlohmann_json::nlohmann_json LABELS system TIMEOUT 120 COST 30)
if(TARGET interop_cyclone_tests)
  add_dependencies(interop_cyclone_tests semmap-launch)
  if(TARGET semmap_cyclone_client)
    add_dependencies(interop_cyclone_tests semmap_cyclone_client semmap_cyclone_client_v2 semmap_cyclone_client_renamed)
    target_compile_definitions(interop_cyclone_tests PRIVATE SEMMAP_HAVE_CYCLONE=1)
  endif()
endif()
