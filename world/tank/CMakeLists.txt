# swarmbuild::tank — the physical tank (Box2D, top-down, one layer): agitated modules, the
# potential flow of open sinks (Eigen), captures; the paper's Fig. 8 trials and their fit.
add_library(swarmbuild_tank
  attraction_trials.cpp
  exponential_fit.cpp
  flow_field.cpp
  tank.cpp)
add_library(swarmbuild::tank ALIAS swarmbuild_tank)
target_link_libraries(swarmbuild_tank PUBLIC swarmbuild::planner Eigen3::Eigen
                      PRIVATE box2d::box2d fmt::fmt Boost::headers)
swarmbuild_warnings(swarmbuild_tank)
