# Runtime: the DDS edge. RAII wrappers, QoS profiles, the Component interface, registry, logging.
# The default profiles file is compiled in, so a binary never falls back to Fast DDS's defaults
# (which would send discovery traffic out of the machine's interfaces).
set(profiles_xml ${CMAKE_SOURCE_DIR}/config/dds/semmap_profiles.xml)
file(READ ${profiles_xml} SEMMAP_PROFILES_XML)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${profiles_xml})
configure_file(src/embedded_profiles.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/embedded_profiles.cpp @ONLY)

semmap_add_library(runtime
  SOURCES src/dds_settings.cpp src/dds_security.cpp src/dds_config.cpp src/participant.cpp src/logger.cpp src/registry.cpp src/convert.cpp
          src/component_host.cpp src/sample_checks.cpp src/sample_drops.cpp src/robot_claims.cpp src/checked_type.cpp
          ${CMAKE_CURRENT_BINARY_DIR}/embedded_profiles.cpp
  PUBLIC_LIBS semmap::core semmap::idl Threads::Threads)

semmap_add_test(runtime_tests
  SOURCES tests/convert_test.cpp tests/registry_test.cpp tests/dds_settings_test.cpp tests/dds_security_test.cpp tests/logger_test.cpp
          tests/pubsub_test.cpp tests/sample_checks_test.cpp tests/hostile_samples_test.cpp
  LIBS semmap::runtime)
