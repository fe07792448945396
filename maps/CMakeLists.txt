# swarmbuild::maps — lattice cells, shape maps, their file formats, the built-in shapes.
# Depends on nothing of the simulator.

# The built-in shapes are the .xyz files in this folder, compiled into the library.
file(GLOB SWARMBUILD_BUILTIN_MAPS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.xyz)
set(SWARMBUILD_BUILTIN_CPP ${CMAKE_CURRENT_BINARY_DIR}/builtin_shapes_data.cpp)
# A ';' would split the command line: pass the list joined by '|'.
string(REPLACE ";" "|" SWARMBUILD_BUILTIN_LIST "${SWARMBUILD_BUILTIN_MAPS}")
add_custom_command(
  OUTPUT ${SWARMBUILD_BUILTIN_CPP}
  COMMAND ${CMAKE_COMMAND} -DOUTPUT=${SWARMBUILD_BUILTIN_CPP}
          -DINPUTS=${SWARMBUILD_BUILTIN_LIST} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_maps.cmake
  DEPENDS ${SWARMBUILD_BUILTIN_MAPS} ${CMAKE_CURRENT_SOURCE_DIR}/embed_maps.cmake
  COMMENT "Embedding the built-in shape maps"
  VERBATIM)

add_library(swarmbuild_maps
  error.cpp
  shape_map.cpp
  shape_io.cpp
  shape_io_common.cpp
  voxel_io.cpp
  shape_generators.cpp
  builtin_shapes.cpp
  ${SWARMBUILD_BUILTIN_CPP})
add_library(swarmbuild::maps ALIAS swarmbuild_maps)
target_include_directories(swarmbuild_maps PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(swarmbuild_maps PUBLIC Eigen3::Eigen PRIVATE fmt::fmt)
swarmbuild_warnings(swarmbuild_maps)
