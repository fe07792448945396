# The swarmbuild command-line program: wires maps, planner and world together.
add_executable(swarmbuild main.cpp async_command.cpp commands.cpp swarm_command.cpp bus_commands.cpp progress_bar.cpp run_outputs.cpp
                          view_command.cpp tank_command.cpp tank_figure.cpp)
target_link_libraries(swarmbuild PRIVATE swarmbuild::agents swarmbuild::view swarmbuild::world swarmbuild::bus swarmbuild::planner swarmbuild::maps
                                         swarmbuild::tank mrpt::img
                                         CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt)
target_include_directories(swarmbuild PRIVATE ${PROJECT_SOURCE_DIR})
target_compile_definitions(swarmbuild PRIVATE SWARMBUILD_VERSION="${PROJECT_VERSION}")
swarmbuild_warnings(swarmbuild)
