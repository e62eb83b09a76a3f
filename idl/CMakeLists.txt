# The IDL types, compiled by fastddsgen at build time into the semmap_idl library.
# One custom command runs fastddsgen over all files at once: an IDL that includes another also
# regenerates the included one, so separate commands would race on the same outputs.
find_program(FASTDDSGEN fastddsgen REQUIRED)

set(SEMMAP_IDL_FILES Common PointCloud Keyframe Trajectory Status Odometry People OccupancyGrid PickSlots DeclutteredGrid FlowMap
    StorageRegions PlaceCategories RobotClaim)
set(idl_out ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(idl_inc ${idl_out}/semmap/msg)

set(idl_sources)
set(idl_outputs)
set(idl_inputs)
foreach(name IN LISTS SEMMAP_IDL_FILES)
  list(APPEND idl_inputs ${CMAKE_CURRENT_SOURCE_DIR}/${name}.idl)
  list(APPEND idl_sources ${idl_inc}/${name}.cxx ${idl_inc}/${name}PubSubTypes.cxx)
  list(APPEND idl_outputs ${idl_inc}/${name}.cxx ${idl_inc}/${name}PubSubTypes.cxx
                          ${idl_inc}/${name}.h ${idl_inc}/${name}PubSubTypes.h)
endforeach()

add_custom_command(
  OUTPUT ${idl_outputs}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${idl_inc}
  COMMAND ${FASTDDSGEN} -replace -d ${idl_inc} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_inputs}
  DEPENDS ${idl_inputs}
  WORKING_DIRECTORY ${CMAKE_CURRENT_SOURCE_DIR}
  COMMENT "fastddsgen: ${SEMMAP_IDL_FILES}"
  VERBATIM)

add_library(semmap_idl ${idl_sources})
add_library(semmap::idl ALIAS semmap_idl)
# Generated headers include each other by bare name, and users include them as <semmap/msg/X.h>.
target_include_directories(semmap_idl SYSTEM PUBLIC ${idl_out} ${idl_inc})
target_link_libraries(semmap_idl PUBLIC fastrtps fastcdr)
# Generated code is not ours to keep warning-free; build it without -Werror.
set_target_properties(semmap_idl PROPERTIES POSITION_INDEPENDENT_CODE ON)

# For other DDS implementations (Cyclone's idlc, ...), the IDL sources are installed as they are.
install(FILES ${idl_inputs} DESTINATION share/semmap/idl)
