# swarmbuild::world — simulated time, arrival models (the paper's Gillespie process; robots
# and Box2D physics later) and the on-line assembly loop that feeds the planner.
add_library(swarmbuild_world
  arrival_model.cpp
  online_assembly.cpp)
add_library(swarmbuild::world ALIAS swarmbuild_world)
target_link_libraries(swarmbuild_world PUBLIC swarmbuild::planner PRIVATE fmt::fmt)
swarmbuild_warnings(swarmbuild_world)
