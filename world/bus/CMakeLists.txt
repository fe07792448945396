# swarmbuild::bus — the central planner as a service and everything that carries its messages:
# the message types (messages.hpp) and their LCM codec, the message bus, event logs and their
# replay, the planner node and its service, and the Gillespie reporter for tests and demos. It
# knows no simulator: world/ drives it in simulated time, the `planner` command on a real bus.
# LCM is wrapped here, in one place: message_codec.cpp is the only file that includes the
# generated types and their wire shapes (wire_shape.cpp walks bytes by a shape, knowing no type);
# message_bus.cpp and event_log.cpp the only ones that include LCM itself.
add_library(swarmbuild_bus
  event_log.cpp
  gillespie_reporter.cpp
  log_replay.cpp
  message_bus.cpp
  message_codec.cpp
  messages.cpp
  planner_node.cpp
  planner_service.cpp
  robot_traffic.cpp
  wire_shape.cpp)
add_library(swarmbuild::bus ALIAS swarmbuild_bus)
target_link_libraries(swarmbuild_bus PUBLIC swarmbuild::planner
                      PRIVATE swarmbuild::lcmtypes PkgConfig::LCM fmt::fmt)
swarmbuild_warnings(swarmbuild_bus)
