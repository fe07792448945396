#pragma once

#include "world/bus/event_log.hpp"
#include "world/bus/planner_node.hpp"
#include "world/bus/robot_traffic.hpp"

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

/// How to replay a log.
struct ReplayOptions {
  /// Re-plan every logged site set from the placements before it (stageSeed(seed, epoch)) and
  /// compare it field by field; compare every logged status's numbers, too.
  bool check = false;
  /// Stop before the first event that would take the planner's clock past this time.
  std::optional<SimTime> until;
  /// Sampling threads for --check (0: one per core); results do not depend on it.
  int threads = 0;
  /// Moments to look at in one pass (in time order): onStop(t, node) is called with the node
  /// as it stands after every event up to t (what `until = t` would leave), once per stop.
  std::vector<SimTime> stops;
  std::function<void(SimTime, const PlannerNode&)> onStop;
};

/// A run rebuilt from its log.
struct LogReplay {
  /// The planner as it stood at the end (or at `until`): state, counters, epoch, history.
  std::unique_ptr<PlannerNode> node;
  /// From the start records.
  std::string startCensusSource;
  std::size_t initiallyAssembled = 0;
  AttachmentRates initialRates;
  std::string initialTarget;
  int64_t events = 0;       ///< Events read (up to `until`).
  int64_t inputs = 0;       ///< Inputs handed to the planner (reports, changes, censuses, stalls).
  int64_t siteSets = 0;     ///< Site sets logged.
  int64_t republished = 0;  ///< Site sets logged again unchanged (recordings of a live bus).
  int64_t statuses = 0;
  int64_t ignored = 0;  ///< Other channels, robot states, faults it ignores, announcements.
  SimTime end = 0;      ///< The planner's clock after the last event replayed.
  bool stoppedAtUntil = false;
  /// With `check`: how many site sets and statuses were compared, and every difference found.
  int64_t checkedSiteSets = 0;
  int64_t checkedStatuses = 0;
  std::vector<std::string> mismatches;
  /// The last status logged, if any.
  std::optional<PlannerStatus> lastStatus;
  /// The robots' states and routes (a swarm's log), up to `until`, with what in them does not
  /// hold together (RobotTraffic::problems(), whether or not `check`).
  RobotTraffic robots;
};

/// Rebuilds a planner run from the events of a log: a PlannerNode built from the start records
/// (status kStarting, target kInForce, start census; in the world of the WorldRecord before
/// them, if any, else the 3-D one) takes every logged input in order, as the
/// live node did; logged site sets are adopted (or, with `check`, re-planned and compared).
/// Placements are checked against the rules and the target as they are applied (the node's
/// counters). Robot states and routes go to LogReplay::robots. Throws Error naming `logName`, the
/// event and what is wrong for a log that cannot be a planner run (no start records, undecodable
/// planner output, epochs out of order).
LogReplay replayLog(const std::vector<LoggedEvent>& events, const std::string& logName,
                    const ReplayOptions& options = {});

/// The same, read from a file (readEventLog, strict).
LogReplay replayLogFile(const std::string& path, const ReplayOptions& options = {});

}  // namespace swarmbuild
