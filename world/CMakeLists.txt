# swarmbuild::world — the simulation: simulated time's event queue, the ways cubes arrive
# (the paper's Gillespie process, the asynchronous deposit model; robots in agents/) and the run
# loops that drive the planner node with them. The planner node and everything that carries
# its messages are the library below, world/bus (swarmbuild::bus), which knows no simulator.
add_subdirectory(bus)
add_subdirectory(view)
# The physical tank (Box2D) and the fluidic transport model: their own library, above this one.
add_subdirectory(tank)

add_library(swarmbuild_world
  arrival_model.cpp
  async_assembly.cpp
  lossy_link.cpp
  online_assembly.cpp
  robot_population.cpp
  stop_reason.cpp
  transport_model.cpp)
add_library(swarmbuild::world ALIAS swarmbuild_world)
target_link_libraries(swarmbuild_world PUBLIC swarmbuild::planner swarmbuild::bus
                      PRIVATE fmt::fmt)
swarmbuild_warnings(swarmbuild_world)
