#pragma once
// A swarm run with its event log, as the swarm's tests read it back: the run, the log's events
// and its bytes; and the check that the planner's log replays with every site set reproduced.
#include "agents/swarm.hpp"
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/log_replay.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <string>
#include <utility>
#include <vector>

namespace swarmbuild::support {

/// One swarm run and the event log it wrote.
struct LoggedSwarm {
  SwarmRun run;
  std::vector<LoggedEvent> events;
  std::string bytes;  ///< The whole log file.
};

/// runSwarm from `start` with an event log written to a scratch directory of its own (removed
/// before it returns).
inline LoggedSwarm runSwarmLogged(const AssemblyState& start, SamplingPlanner planner,
                                  const SwarmConfig& config, uint64_t seed) {
  const ScratchDir scratch("swarm_log");
  const std::string path = (scratch.path() / "events.lcm").string();
  LoggedSwarm out;
  {
    EventLogWriter log(path);
    out.run = runSwarm(start, std::move(planner), config, seed, &log);
    log.flush();
  }
  out.events = readEventLog(path).events;
  out.bytes = slurp(path);
  return out;
}

/// Expects `replay --check` of the log to reproduce every site set, and to check at least one,
/// and to find the robots' traffic consistent.
inline void expectReplaysExactly(const LoggedSwarm& logged) {
  ReplayOptions options;
  options.check = true;
  const LogReplay replay = replayLog(logged.events, "events.lcm", options);
  EXPECT_TRUE(replay.mismatches.empty()) << replay.mismatches.front();
  EXPECT_GT(replay.checkedSiteSets, 0u);
  // The robots' traffic holds together: routes, states and no two robots in one cell.
  EXPECT_TRUE(replay.robots.problems().empty()) << replay.robots.problems().front();
}

}  // namespace swarmbuild::support
