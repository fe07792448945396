#pragma once

#include <string_view>

namespace swarmbuild {

/// Why a simulated construction run ended (the asynchronous model, the swarm, any transport
/// model). Each has one text, the one written to summary.json and the log's final status.
enum class StopReason {
  kComplete,                ///< The target is built (and, where a bus carries reports, known).
  kPlannerDead,             ///< The planner node found no assembly sequence: a dead state.
  kNoRobotLeft,             ///< Every robot failed and none is due to replace one.
  kBlockedByStalledRobots,  ///< No progress, and stalled robots stand in unfilled target cells.
  kNoProgress,              ///< No cube placed for the configured time.
  kTimeLimit,               ///< The next event lies beyond the simulated time limit.
  kNoEventLeft,             ///< Nothing was left to happen.
};

/// "complete", "planner dead", "no robot left", "blocked by stalled robots", "no progress",
/// "time limit", "no event left".
std::string_view toString(StopReason reason);

}  // namespace swarmbuild
