#pragma once

#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/message_bus.hpp"
#include "world/event_queue.hpp"

#include <cstdint>
#include <functional>
#include <string>

namespace swarmbuild {

/// What becomes of a robot that stalls on the lattice (docs/swarm.md, "Failures"). Its fault is
/// a message to the planner on channels::kFault, sent at once by the cubes or ground cells it
/// stands on: with a rescue delay (rescueAfterSeconds >= 0) a kRobotStalled, and after the
/// delay a rescuer carries the dead robot off the lattice to a depot, which clears its cell, and
/// a kRobotRecovered follows; without one, a kRobotAbandoned: the robot stays for good, and the
/// planner gives its cell up (PlannerNode::onFault). Not thread safe; the queue and bus must
/// outlive it.
class StallRescue {
 public:
  /// `delivered` runs after each fault is published (the owner lets the planner hear it).
  /// `rescueAfterSeconds` < 0: no rescue.
  StallRescue(EventQueue& queue, MessageBus& bus, double rescueAfterSeconds,
              std::function<void()> delivered);

  /// Robot `robot` has just stalled in `cell` (now): publishes its fault (`detail`: one line)
  /// and, with rescue, schedules `carryOff` (which takes the robot out of its cell) and then
  /// the kRobotRecovered.
  void stalled(const std::string& robot, Cell cell, const std::string& detail,
               std::function<void()> carryOff);

  /// Dead robots carried off so far.
  int rescued() const { return rescued_; }
  /// True when stalled robots are rescued.
  bool rescues() const { return rescueAfter_ >= 0; }

 private:
  void publish(FaultKind kind, const std::string& robot, Cell cell, const std::string& detail);

  EventQueue* queue_;
  MessageBus* bus_;
  SimTime rescueAfter_;
  std::function<void()> delivered_;
  int rescued_ = 0;
};

}  // namespace swarmbuild
