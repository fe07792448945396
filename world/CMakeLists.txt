# swarmbuild::world — simulated time, arrival models (the paper's Gillespie process; robots
# and Box2D physics later), the on-line assembly loop that feeds the planner, and the message
# bus: the planner as a service (planner_node, planner_service), event logs and their replay.
# LCM is wrapped here, in one place: message_codec.cpp is the only file that includes the
# generated types; message_bus.cpp and event_log.cpp the only ones that include LCM itself.
add_library(swarmbuild_world
  arrival_model.cpp
  async_assembly.cpp
  assembly_logger.cpp
  event_log.cpp
  gillespie_reporter.cpp
  log_replay.cpp
  message_bus.cpp
  message_codec.cpp
  messages.cpp
  online_assembly.cpp
  planner_node.cpp
  planner_service.cpp)
add_library(swarmbuild::world ALIAS swarmbuild_world)
target_link_libraries(swarmbuild_world PUBLIC swarmbuild::planner
                      PRIVATE swarmbuild::lcmtypes PkgConfig::LCM fmt::fmt)
swarmbuild_warnings(swarmbuild_world)
