#pragma once

#include "agents/motion_planner.hpp"
#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <deque>
#include <span>
#include <string>
#include <vector>

namespace swarmbuild {

class EventLogWriter;
class MessageBus;

/// Every swarm robot's movement as typed messages (world/bus/messages.hpp): its routes as
/// planned, with the time it enters each cell (RobotRoute, SWARMBUILD_ROBOT_ROUTE), an end
/// wherever a route is cut short, and one RobotState per change of mode, cube or goal
/// (SWARMBUILD_ROBOT_STATE). Routes, not ticks: a step the robot takes as its route predicted
/// is not sent; a step the route did not predict (after a wait, a random step) starts a new
/// route, so that a reader's position at any time (RobotTraffic) is exactly the robot's.
///
/// It only writes: it draws no random numbers and schedules nothing, so the robots do the same
/// with or without it. Messages go to the event log and the live bus given (either may be
/// null), stamped with simulated time.
class RobotLog {
 public:
  RobotLog(EventLogWriter* log, MessageBus* live, const MotionPlannerConfig& speeds)
      : log_(log), live_(live), speeds_(speeds) {}

  /// Whether anything is written at all.
  bool enabled() const { return log_ != nullptr || live_ != nullptr; }
  /// The name of robot `id` in messages ("robot-3": the name its faults carry).
  static std::string robotName(int id);

  /// Robot `id` joins at `now`, picking up a cube in the depot at `depot`. A robot that comes
  /// in place of a failed one (`replacement`) takes the place of the earliest failed robot not
  /// yet replaced: that one becomes kReplaced if it was gone (one stalled on the lattice stays
  /// kFailed, an obstacle still).
  void added(int id, SimTime now, Cell depot, bool replacement);
  /// Its state now; sent when the mode, the cube or the goal changed.
  void state(int id, SimTime now, RobotMode mode, Cell position, bool carrying, Cell goal,
             int64_t siteEpoch, int deposits);
  /// A route planned at `now` from cells[0], where it stands, taken at once (its first step
  /// now, each next one after the time of the step before it, as the swarm steps).
  void planned(int id, SimTime now, std::span<const Cell> cells, RobotRoute::Reason reason,
               bool carrying, Cell goal);
  /// It stepped from `from` into ahead[0] now and will go on along the rest of `ahead` (empty
  /// after ahead[0] for a random step). Sends a new route (`reason`) unless its route said so.
  void moved(int id, SimTime now, Cell from, std::span<const Cell> ahead, bool carrying,
             RobotRoute::Reason reason);
  /// Its route stops now where it stands, at `where` (a robot in the way, a re-plan, a failure):
  /// sends an end if the route held steps not yet taken.
  void stopped(int id, SimTime now, Cell where, RobotRoute::Reason reason);

  int64_t routesSent() const { return routes_; }
  int64_t statesSent() const { return states_; }

 private:
  struct Track {
    RobotState last;  // the last state sent
    bool sent = false;
    std::vector<Cell> cells;  // the route in force
    std::vector<SimTime> enterAt;
    std::size_t taken = 0;  // index of the cell it stands in
    bool failed = false;
  };
  Track& track(int id);
  void send(SimTime now, const Message& message);
  void sendRoute(int id, SimTime now, std::vector<Cell> cells, RobotRoute::Reason reason,
                 bool carrying, Cell goal);

  EventLogWriter* log_;
  MessageBus* live_;
  MotionPlannerConfig speeds_;
  std::vector<Track> tracks_;
  std::deque<int> failedNotReplaced_;
  int64_t routes_ = 0;
  int64_t states_ = 0;
};

}  // namespace swarmbuild
