#pragma once

#include "maps/cell.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/messages.hpp"
#include "world/bus/robot_traffic.hpp"

#include <algorithm>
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
  std::vector<Cell> target;  ///< Every cell of the target in force, in cell order.
  std::vector<Built> built;  ///< Every cube known at `at`, in placement order.
  std::vector<Cell> sites;   ///< Promoted sites outstanding at `at` (not yet built).
  /// Each robot's latest state logged at or before `at`; on the lattice, in the cell its
  /// logged route has it in at `at` (RobotTraffic).
  std::vector<RobotState> robots;
  std::vector<Cell> depots;  ///< The cells of the depots robots were in, up to `at`.

  std::size_t targetCubes() const { return target.size(); }
  /// Robots whose latest state is not failed (nor gone, nor replaced).
  std::size_t activeRobots() const {
    return static_cast<std::size_t>(std::count_if(robots.begin(), robots.end(), [](const auto& r) {
      return r.mode != RobotMode::kFailed && r.mode != RobotMode::kGone &&
             r.mode != RobotMode::kReplaced;
    }));
  }
};

/// A run's event log, read once, from which any moments are rebuilt. `run` is a run's output
/// directory (its events.lcm, and its summary.json if there is one, for the command) or an
/// events.lcm. Throws Error naming the log for a log that cannot be read or holds no events.
class RunLog {
 public:
  explicit RunLog(const std::string& run);

  const std::string& path() const { return path_; }
  /// The time of the log's last event.
  SimTime end() const { return end_; }
  /// The moment `seconds` (default: the end). Throws Error, naming the log, for a time before
  /// 0 or past the end, and for a log that is not a planner's run.
  RunSnapshot at(std::optional<double> seconds = std::nullopt) const;
  /// The moments `times` (in order, from 0 to end()), rebuilt in one pass of replay.
  std::vector<RunSnapshot> at(const std::vector<SimTime>& times) const;

 private:
  std::string path_;
  std::string command_;  // from summary.json, if any
  std::vector<LoggedEvent> events_;
  SimTime end_ = 0;
};

/// RunLog(run).at(atSeconds).
RunSnapshot snapshotAt(const std::string& run, std::optional<double> atSeconds = std::nullopt);

}  // namespace swarmbuild
