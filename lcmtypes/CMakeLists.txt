# swarmbuild::lcmtypes — the LCM message types (package swarmbuild_v1; the version is part of
# the name so that logs stay readable after the types change). C++ headers are generated with
# lcm-gen at build time into the build tree, never committed. Only world/bus/message_codec.cpp
# includes them: the rest of the code sees our own types (world/bus/messages.hpp).
file(GLOB SWARMBUILD_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
set(SWARMBUILD_LCM_HPATH ${CMAKE_CURRENT_BINARY_DIR}/include)
set(SWARMBUILD_LCM_HEADERS)
foreach(type_file ${SWARMBUILD_LCM_TYPES})
  # One struct per file, named after it: cell_t.lcm holds swarmbuild_v1.cell_t.
  get_filename_component(type_name ${type_file} NAME_WE)
  list(APPEND SWARMBUILD_LCM_HEADERS ${SWARMBUILD_LCM_HPATH}/swarmbuild_v1/${type_name}.hpp)
endforeach()
add_custom_command(
  OUTPUT ${SWARMBUILD_LCM_HEADERS}
  COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath ${SWARMBUILD_LCM_HPATH} ${SWARMBUILD_LCM_TYPES}
  DEPENDS ${SWARMBUILD_LCM_TYPES}
  COMMENT "Generating the C++ LCM types (lcm-gen)"
  VERBATIM)
add_custom_target(swarmbuild_lcmtypes_generate DEPENDS ${SWARMBUILD_LCM_HEADERS})

add_library(swarmbuild_lcmtypes INTERFACE)
add_library(swarmbuild::lcmtypes ALIAS swarmbuild_lcmtypes)
# SYSTEM: warnings in generated code are not ours to fix.
target_include_directories(swarmbuild_lcmtypes SYSTEM INTERFACE ${SWARMBUILD_LCM_HPATH})
target_link_libraries(swarmbuild_lcmtypes INTERFACE PkgConfig::LCM)
add_dependencies(swarmbuild_lcmtypes swarmbuild_lcmtypes_generate)
