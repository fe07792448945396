# The swarmbuild command-line program: wires maps, planner and world together.
add_executable(swarmbuild main.cpp async_command.cpp commands.cpp swarm_command.cpp bus_commands.cpp progress_bar.cpp run_outputs.cpp
                          view_command.cpp run_directory.cpp flags_command.cpp tank_command.cpp
                          export_command.cpp fluidic_command.cpp)
target_link_libraries(swarmbuild PRIVATE swarmbuild::agents swarmbuild::view swarmbuild::world swarmbuild::bus swarmbuild::planner swarmbuild::maps
                                         swarmbuild::tank
                                         CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(swarmbuild PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(swarmbuild PRIVATE SWARMBUILD_VERSION="${PROJECT_VERSION}")
swarmbuild_warnings(swarmbuild)
# The renderer plugin the program loads to draw (world/view/renderer.hpp): built with it.
add_dependencies(swarmbuild swarmbuild_render)
# The commit the build was configured from, for each run's manifest.json (one file only, so
# that a new commit recompiles nothing else).
execute_process(COMMAND git rev-parse HEAD WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
                OUTPUT_VARIABLE SWARMBUILD_GIT_COMMIT OUTPUT_STRIP_TRAILING_WHITESPACE
                ERROR_QUIET RESULT_VARIABLE git_result)
if(NOT git_result EQUAL 0 OR SWARMBUILD_GIT_COMMIT STREQUAL "")
  set(SWARMBUILD_GIT_COMMIT "unknown")
endif()
set_source_files_properties(run_directory.cpp PROPERTIES
                            COMPILE_DEFINITIONS SWARMBUILD_GIT_COMMIT="${SWARMBUILD_GIT_COMMIT}")
