# swarmbuild::agents — the robots' side: the work area they move in, the climbable space they
# plan against, their motion planner, the structure's site caches (structure_caches.cpp), the
# robot controllers that decide what a robot does (robot_controller.hpp), and the swarm, the
# transport model that puts them to work with the planner node over the message bus (swarm.cpp;
# swarm_internal.hpp says which swarm_*.cpp holds what). OMPL is wrapped here, in one place:
# motion_planner.cpp is the only file that includes it; the rest of the code sees cells, routes
# and seconds.
add_library(swarmbuild_agents
  climbable_space.cpp
  depot_patch.cpp
  motion_planner.cpp
  robot_log.cpp
  site_memory_controllers.cpp
  stall_rescue.cpp
  structure_caches.cpp
  swarm.cpp
  swarm_depots.cpp
  swarm_motion.cpp
  swarm_sites.cpp
  touched_caches.cpp
  work_area.cpp)
add_library(swarmbuild::agents ALIAS swarmbuild_agents)
# OMPL 1.5.2 from Debian has no imported target. Its headers are SYSTEM: they are not
# warning-clean under our flags.
target_include_directories(swarmbuild_agents SYSTEM PRIVATE ${OMPL_INCLUDE_DIRS})
# Debian's omplConfig.cmake appends Boost's and ODE's development libraries to OMPL_LIBRARIES;
# libompl.so links them itself, and their -dev packages need not be installed: libompl alone.
list(GET OMPL_LIBRARIES 0 SWARMBUILD_OMPL_LIBRARY)
target_link_libraries(swarmbuild_agents PUBLIC swarmbuild::planner swarmbuild::world
                      PRIVATE ${SWARMBUILD_OMPL_LIBRARY} Boost::headers fmt::fmt)
swarmbuild_warnings(swarmbuild_agents)
