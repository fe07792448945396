#pragma once

#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <queue>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

namespace swarmbuild {

/// Every robot's movement rebuilt from its logged states and routes (agents/robot_log.hpp):
/// take the messages in log order, then ask where each robot is at any time not before the
/// last one taken. While it takes them it checks that they make one consistent traffic: each
/// route a chain of face neighbours entered in time order, starting where the robot stands;
/// an end where its route had it; a state on the lattice where its route had it; each robot's
/// messages in time order; and no two robots on the lattice in one cell at any time, nor
/// robots that trade cells (or move round a ring) at one moment, which robots stepping one at
/// a time into free cells cannot do. A robot holds its cell from the moment it enters until
/// the moment it leaves, so one may enter where another left at the same moment. What does
/// not hold is listed in problems().
class RobotTraffic {
 public:
  /// Takes a RobotState or a RobotRoute (anything else is ignored). `where` names the event
  /// in problem texts.
  void take(const Message& message, const std::string& where = {});
  /// Checks the cells held up to and including `end` (the log's last moment): until then the
  /// moments after the last message taken are not checked.
  void finish(SimTime end);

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
    std::string name;
    int index = 0;  // order of first message: the order problems of one moment are named in
    std::optional<RobotState> state;
    std::optional<RobotRoute> route;
    SimTime last = 0;
    std::optional<Cell> held;  // the lattice cell it holds, as checked up to `settled_`
  };
  static Cell cellAt(const RobotRoute& route, SimTime t);
  /// The lattice cell the robot stands in at `t` by its messages so far (none off the lattice).
  static std::optional<Cell> latticeCell(const Track& track, SimTime t);
  Track& track(const std::string& name);
  /// Marks that robot `index` may change cells at `t` (a message, a step its route predicts).
  void mayMove(SimTime t, int index);
  /// Checks every moment before `t` at which a robot may have changed cells.
  void settleBefore(SimTime t);
  /// One moment: every robot that may have moved leaves its cell, then enters its new one.
  void settle(SimTime t, std::vector<int>& moving);
  /// Whether the route has the robot in `c` at `t`, or just before a step it takes at `t`.
  static bool standsAt(const RobotRoute& route, SimTime t, Cell c);
  void problem(const std::string& where, const std::string& what);

  std::map<std::string, Track> robots_;
  std::vector<Track*> byIndex_;
  std::unordered_map<Cell, int, CellHash> holder_;  // each held lattice cell: who holds it
  // The moments at which robots may change cells, earliest first: (time, robot index).
  std::priority_queue<std::pair<SimTime, int>, std::vector<std::pair<SimTime, int>>, std::greater<>>
      moves_;
  std::optional<SimTime> settled_;  // the last moment checked
  std::map<Cell, int> depots_;
  std::vector<std::string> problems_;
  int64_t states_ = 0;
  int64_t routes_ = 0;
  int64_t ends_ = 0;
};

}  // namespace swarmbuild
