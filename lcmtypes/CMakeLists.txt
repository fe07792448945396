# swarmbuild::lcmtypes — the LCM message types (package swarmbuild_v1; the version is part of
# the name so that logs stay readable after the types change). Generated at build time into the
# build tree, never committed: the C++ types by lcm-gen, and their wire shapes (what the decoder
# checks bytes against before lcm-gen's decoder trusts them) by scripts/generate_wire_shapes.py,
# as <PACKAGE/wire_shapes.hpp>. Only world/bus/message_codec.cpp includes them: the rest of the
# code sees our own types (world/bus/messages.hpp).

set(SWARMBUILD_WIRE_SHAPE_GENERATOR ${PROJECT_SOURCE_DIR}/scripts/generate_wire_shapes.py
    CACHE INTERNAL "The generator of <PACKAGE/wire_shapes.hpp>")

# swarmbuild_lcm_types(TARGET PACKAGE LCM_FILES...): an INTERFACE library TARGET whose include
# directory holds the lcm-gen C++ types of LCM_FILES (one struct per file, named after it:
# cell_t.lcm holds PACKAGE.cell_t) and <PACKAGE/wire_shapes.hpp>. A .lcm construct the
# generator does not understand fails the build with FILE:LINE: error: ...
# wire_shapes.hpp includes world/bus/wire_shape.hpp: include it from targets that see the
# repository root (swarmbuild::maps and above).
function(swarmbuild_lcm_types target package)
  set(lcm_files ${ARGN})
  set(hpath ${CMAKE_CURRENT_BINARY_DIR}/${target}/include)
  string(REPLACE "." "/" package_dir ${package})
  set(headers)
  foreach(type_file ${lcm_files})
    get_filename_component(type_name ${type_file} NAME_WE)
    list(APPEND headers ${hpath}/${package_dir}/${type_name}.hpp)
  endforeach()
  set(wire_shapes ${hpath}/${package_dir}/wire_shapes.hpp)
  add_custom_command(
    OUTPUT ${headers}
    COMMAND ${LCM_GEN_EXECUTABLE} --cpp --cpp-hpath ${hpath} ${lcm_files}
    DEPENDS ${lcm_files}
    COMMENT "Generating the C++ LCM types of ${target} (lcm-gen)"
    VERBATIM)
  add_custom_command(
    OUTPUT ${wire_shapes}
    COMMAND ${Python3_EXECUTABLE} ${SWARMBUILD_WIRE_SHAPE_GENERATOR} --output ${wire_shapes}
            ${lcm_files}
    DEPENDS ${lcm_files} ${SWARMBUILD_WIRE_SHAPE_GENERATOR}
    COMMENT "Generating the wire shapes of ${target} (scripts/generate_wire_shapes.py)"
    VERBATIM)
  add_custom_target(${target}_generate DEPENDS ${headers} ${wire_shapes})

  add_library(${target} INTERFACE)
  # SYSTEM: warnings in generated code are not ours to fix.
  target_include_directories(${target} SYSTEM INTERFACE ${hpath})
  target_link_libraries(${target} INTERFACE PkgConfig::LCM)
  add_dependencies(${target} ${target}_generate)
endfunction()

file(GLOB SWARMBUILD_LCM_TYPES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.lcm)
swarmbuild_lcm_types(swarmbuild_lcmtypes swarmbuild_v1 ${SWARMBUILD_LCM_TYPES})
add_library(swarmbuild::lcmtypes ALIAS swarmbuild_lcmtypes)
