#pragma once

#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <cstddef>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

/// One moment of a run, rebuilt from its event log alone: what a picture of it shows.
struct RunSnapshot {
  std::string log;      ///< The event log read.
  std::string command;  ///< The command that made the run (summary.json), else the node's name.
  std::string shape;    ///< The target in force at `at`.
  SimTime at = 0;       ///< The moment shown.
  SimTime end = 0;      ///< The time of the log's last event.

  struct Built {
    Cell cell;
    SimTime t = 0;         ///< When it was placed (0 for cubes built at the start).
    bool initial = false;  ///< Built before the run started (the start census).
  };
  std::vector<Cell> target;        ///< Every cell of the target in force, in cell order.
  std::vector<Built> built;        ///< Every cube known at `at`, in placement order.
  std::vector<Cell> sites;         ///< Promoted sites outstanding at `at` (not yet built).
  std::vector<RobotState> robots;  ///< Each robot's latest state logged at or before `at`.

  std::size_t targetCubes() const { return target.size(); }
  /// Robots whose latest state is not failed.
  std::size_t activeRobots() const;
};

/// The moment `atSeconds` (default: the end) of the run whose event log is `run`: a run's
/// output directory (its events.lcm, and its summary.json if there is one, for the command)
/// or an events.lcm. Throws Error naming the log for a log that is not a run, and for a time
/// before 0 or past the log's last event.
RunSnapshot snapshotAt(const std::string& run, std::optional<double> atSeconds = std::nullopt);

}  // namespace swarmbuild
