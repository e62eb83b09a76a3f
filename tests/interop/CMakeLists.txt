# The Cyclone DDS interoperability client (tests/interop_cyclone_test.cpp runs it against a real
# semmap-launch). Its types are compiled from semmap's own idl/ by Cyclone's idlc (C API; Debian
# has no C++ binding for Cyclone 0.10), in the build tree, never committed.
# Included by tests/CMakeLists.txt only when CycloneDDS was found.

# semmap_cyclone_types(TARGET OUT_DIR IDL_FILE...): one idlc run per file (idlc takes one file),
# all in one custom command; a static C library of the generated code.
function(semmap_cyclone_types target out_dir)
  set(commands)
  set(sources)
  set(outputs)
  foreach(idl IN LISTS ARGN)
    get_filename_component(name ${idl} NAME_WE)
    list(APPEND sources ${out_dir}/${name}.c)
    list(APPEND outputs ${out_dir}/${name}.c ${out_dir}/${name}.h)
    # -x final: what fastddsgen 2.3 / Fast DDS 2.9 make of a struct without an annotation (plain
    # XCDR1, no member headers); said explicitly so a future idlc default cannot change it.
    list(APPEND commands COMMAND ${SEMMAP_IDLC} -x final -I ${CMAKE_SOURCE_DIR}/idl -o ${out_dir} ${idl})
  endforeach()
  add_custom_command(
    OUTPUT ${outputs}
    COMMAND ${CMAKE_COMMAND} -E make_directory ${out_dir}
    ${commands}
    DEPENDS ${ARGN}
    COMMENT "idlc: ${target}"
    VERBATIM)
  add_library(${target} STATIC ${sources})
  target_include_directories(${target} SYSTEM PUBLIC ${out_dir})
  target_link_libraries(${target} PUBLIC CycloneDDS::ddsc)
endfunction()

find_program(SEMMAP_IDLC idlc REQUIRED)
set(map_idl Common OccupancyGrid DeclutteredGrid PickSlots StorageRegions FlowMap PlaceCategories)
# Variants: the current idl/, and two other "versions" of it for the IDL-mismatch test, each
# replacing some of idl/'s files: idl_v2/ (a field added, same type name) and idl_renamed/ (the
# type renamed).
foreach(variant IN ITEMS current v2 renamed)
  set(files)
  foreach(name IN LISTS map_idl)
    if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/idl_${variant}/${name}.idl)
      list(APPEND files ${CMAKE_CURRENT_SOURCE_DIR}/idl_${variant}/${name}.idl)
    else()
      list(APPEND files ${CMAKE_SOURCE_DIR}/idl/${name}.idl)
    endif()
  endforeach()
  semmap_cyclone_types(semmap_cyclone_types_${variant} ${CMAKE_CURRENT_BINARY_DIR}/generated/${variant} ${files})
endforeach()

# The client (semmap_cyclone_client), and the same client built against the other versions
# (semmap_cyclone_client_v2, semmap_cyclone_client_renamed: fleet managers on another IDL).
foreach(variant IN ITEMS current v2 renamed)
  if(variant STREQUAL "current")
    set(target semmap_cyclone_client)
  else()
    set(target semmap_cyclone_client_${variant})
  endif()
  add_executable(${target} cyclone_client.cpp received_maps.cpp)
  target_link_libraries(${target} PRIVATE semmap_cyclone_types_${variant} semmap::core nlohmann_json::nlohmann_json
                                          CLI11::CLI11)
  target_compile_definitions(${target} PRIVATE
    SEMMAP_CYCLONE_DEFAULT_CONFIG="${CMAKE_SOURCE_DIR}/config/dds/cyclone_local.xml")
  if(variant STREQUAL "renamed")
    target_compile_definitions(${target} PRIVATE SEMMAP_CLIENT_IDL_RENAMED)
  endif()
  semmap_target_defaults(${target})
endforeach()

semmap_add_test(interop_received_maps_tests SOURCES received_maps_test.cpp received_maps.cpp
  LIBS semmap_cyclone_types_current semmap::core nlohmann_json::nlohmann_json)
if(TARGET interop_received_maps_tests)
  target_include_directories(interop_received_maps_tests PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endif()
