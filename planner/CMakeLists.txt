# swarmbuild::planner — the assembly rules and the on-line sampling planner of Tolley & Lipson
# (Algorithms 1 and 2, site heuristics, time estimates). Knows nothing of how cubes arrive.
add_library(swarmbuild_planner
  assembly_run.cpp
  assembly_state.cpp
  attachment_rates.cpp
  calibrated_estimate.cpp
  lattice_grid.cpp
  lattice_world.cpp
  plane_cut_check.cpp
  rules.cpp
  sampling_planner.cpp
  site_safety.cpp
  sequence_generator.cpp
  time_estimate.cpp
  worker_pool.cpp)
add_library(swarmbuild::planner ALIAS swarmbuild_planner)
target_link_libraries(swarmbuild_planner PUBLIC swarmbuild::maps Threads::Threads
                                         PRIVATE fmt::fmt Boost::headers nlohmann_json::nlohmann_json)
swarmbuild_warnings(swarmbuild_planner)
