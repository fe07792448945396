#pragma once

#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

/// Every robot's movement rebuilt from its logged states and routes (agents/robot_log.hpp):
/// take the messages in log order, then ask where each robot is at any time not before the
/// last one taken. While it takes them it checks that they make one consistent traffic: each
/// route a chain of face neighbours entered in time order, starting where the robot stands;
/// an end where its route had it; a state on the lattice where its route had it; each robot's
/// messages in time order. What does not hold is listed in problems().
class RobotTraffic {
 public:
  /// Takes a RobotState or a RobotRoute (anything else is ignored). `where` names the event
  /// in problem texts.
  void take(const Message& message, const std::string& where = {});

  /// Each robot's state at `t` (by name): the mode, cube, goal and counts of its latest state,
  /// and, on the lattice, the cell its route has it in at `t`.
  std::vector<RobotState> at(SimTime t) const;
  /// The cell robot `name` stands in at `t` by its route (its state's cell before any route);
  /// nullopt for a robot never seen.
  std::optional<Cell> position(const std::string& name, SimTime t) const;
  /// The depot cells: where robots were in a depot.
  std::vector<Cell> depots() const;

  const std::vector<std::string>& problems() const { return problems_; }
  int64_t states() const { return states_; }
  int64_t routes() const { return routes_; }
  int64_t ends() const { return ends_; }
  std::size_t robots() const { return robots_.size(); }

 private:
  struct Track {
    std::optional<RobotState> state;
    std::optional<RobotRoute> route;
    SimTime last = 0;
  };
  static Cell cellAt(const RobotRoute& route, SimTime t);
  /// Whether the route has the robot in `c` at `t`, or just before a step it takes at `t`.
  static bool standsAt(const RobotRoute& route, SimTime t, Cell c);
  void problem(const std::string& where, const std::string& what);

  std::map<std::string, Track> robots_;
  std::map<Cell, int> depots_;
  std::vector<std::string> problems_;
  int64_t states_ = 0;
  int64_t routes_ = 0;
  int64_t ends_ = 0;
};

}  // namespace swarmbuild
