# swarmbuild::tank — the physical tank (Box2D, top-down, one layer): agitated modules, the
# potential flow of open sinks (Eigen), captures; the paper's Fig. 8 trials and their fit; and
# the fluidic transport model, which drives the planner node (swarmbuild::world) with captures.
add_library(swarmbuild_tank
  attraction_trials.cpp
  exponential_fit.cpp
  fluidic_assembly.cpp
  flow_field.cpp
  tank.cpp)
add_library(swarmbuild::tank ALIAS swarmbuild_tank)
target_link_libraries(swarmbuild_tank PUBLIC swarmbuild::planner swarmbuild::world Eigen3::Eigen
                      PRIVATE box2d::box2d fmt::fmt Boost::headers)
swarmbuild_warnings(swarmbuild_tank)
