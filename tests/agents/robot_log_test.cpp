// Every robot's movement in a swarm's event log (agents/robot_log, world/bus/robot_traffic):
// the positions rebuilt from the logged routes are the simulation's own, routes end where they
// are cut short, the traffic repeats for a seed, a changed robot message is caught, and the
// live bus carries the same messages as the log.
#include "agents/robot_log.hpp"
#include "agents/swarm.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/log_replay.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/message_codec.hpp"
#include "world/bus/robot_traffic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;

ShapeMap builtin(const char* name) { return loadBuiltinShape(*findBuiltinShape(name)); }

SamplingPlanner planner() {
  return SamplingPlanner({40, 4, SiteHeuristic::kQuickest, 1, SiteSafety::kJoint},
                         AttachmentRates::experimental());
}

bool isRobotChannel(const std::string& channel) {
  return channel == channels::kRobotState || channel == channels::kRobotRoute;
}

// A crowded run: robots in each other's way (blocked routes end, and resume), and failures.
SwarmConfig crowded() {
  SwarmConfig c;
  c.robots = 40;
  c.controller = "nearest";
  c.robotFailureRate = 2;
  c.failureMode = FailureMode::kVanish;  // gone, then replaced
  c.replaceAfterSeconds = 30;
  return c;
}

struct LoggedRun {
  SwarmRun run;
  std::vector<LoggedEvent> events;
};

LoggedRun runLogged(const fs::path& path, const char* shape, const SwarmConfig& c, uint64_t seed,
                    MessageBus* live = nullptr) {
  LoggedRun out;
  {
    EventLogWriter log(path.string());
    out.run = runSwarm(AssemblyState(builtin(shape)), planner(), c, seed, &log, {}, live);
  }
  out.events = readEventLog(path.string()).events;
  return out;
}

TEST(RobotLogTest, PositionsRebuiltFromTheLogAreTheSimulations) {
  const support::ScratchDir scratch("robot_log");
  const LoggedRun r = runLogged(scratch.path() / "events.lcm", "wall", crowded(), 4);
  ASSERT_FALSE(r.run.positionChecks.empty());

  RobotTraffic traffic;
  std::map<std::string, SimTime> lastMessage;
  std::size_t next = 0;
  int compared = 0, standing = 0, skipped = 0;
  const auto& checks = r.run.positionChecks;
  for (std::size_t c = 0; c < checks.size(); ++c) {
    const SimTime t = checks[c].t;
    for (; next < r.events.size() && r.events[next].timestamp <= t; ++next) {
      const LoggedEvent& e = r.events[next];
      if (!isRobotChannel(e.channel)) continue;
      const Message m = decodeMessage(e.channel, e.data);
      traffic.take(m);
      lastMessage[std::holds_alternative<RobotState>(m) ? std::get<RobotState>(m).robot
                                                        : std::get<RobotRoute>(m).robot] =
          e.timestamp;
    }
    const std::string name = RobotLog::robotName(checks[c].robot);
    const std::optional<Cell> now = traffic.position(name, t);
    ASSERT_TRUE(now.has_value()) << name;
    // A robot that moves (or is logged) at the very moment of the sample may have done so
    // just after it: those are left out (few).
    if (lastMessage[name] == t || traffic.position(name, t - 1) != now) {
      ++skipped;
      continue;
    }
    ++compared;
    const auto states = traffic.at(t);
    const auto it = std::find_if(states.begin(), states.end(),
                                 [&](const RobotState& s) { return s.robot == name; });
    ASSERT_NE(it, states.end());
    EXPECT_EQ(onLattice(it->mode), checks[c].onLattice)
        << name << " at " << t << ": " << robotModeName(it->mode);
    if (checks[c].onLattice) {
      ++standing;
      EXPECT_EQ(*now, checks[c].cell) << name << " at " << t;
    }
  }
  EXPECT_TRUE(traffic.problems().empty()) << traffic.problems().front();
  EXPECT_GT(compared, 100);
  EXPECT_GT(standing, 50);
  EXPECT_LT(skipped * 10, compared) << "skipped " << skipped;
}

TEST(RobotLogTest, RoutesEndWhereTheyAreCutShort) {
  const support::ScratchDir scratch("robot_log");
  const LoggedRun r = runLogged(scratch.path() / "events.lcm", "wall", crowded(), 4);
  std::map<std::string, RobotRoute> current;
  std::map<RobotRoute::Reason, int> ends, routes;
  int failedStates = 0, replaced = 0;
  for (const LoggedEvent& e : r.events) {
    if (e.channel == channels::kRobotState) {
      const auto s = std::get<RobotState>(decodeMessage(e.channel, e.data));
      failedStates += s.mode == RobotMode::kFailed || s.mode == RobotMode::kGone ? 1 : 0;
      replaced += s.mode == RobotMode::kReplaced ? 1 : 0;
      continue;
    }
    if (e.channel != channels::kRobotRoute) continue;
    const auto route = std::get<RobotRoute>(decodeMessage(e.channel, e.data));
    EXPECT_EQ(route.utime, e.timestamp);
    if (route.kind == RobotRoute::Kind::kEnd) {
      ++ends[route.reason];
      EXPECT_TRUE(route.reason == RobotRoute::Reason::kBlocked ||
                  route.reason == RobotRoute::Reason::kReplan ||
                  route.reason == RobotRoute::Reason::kFailed)
          << routeReasonName(route.reason);
      // It cut a route that still had steps to take, at or after this moment.
      ASSERT_EQ(current.count(route.robot), 1u) << route.robot;
      const RobotRoute& cut = current[route.robot];
      EXPECT_GE(cut.enterAt.back(), route.utime) << route.robot;
      EXPECT_GT(cut.cells.size(), 1u);
    } else {
      ++routes[route.reason];
    }
    current[route.robot] = route;
  }
  EXPECT_GT(ends[RobotRoute::Reason::kBlocked], 0);
  EXPECT_GT(routes[RobotRoute::Reason::kToSite], 0);
  EXPECT_GT(routes[RobotRoute::Reason::kToDepot], 0);
  EXPECT_GT(routes[RobotRoute::Reason::kResumed], 0);
  EXPECT_GT(failedStates, 0);
  EXPECT_GT(replaced, 0);
  int failures = 0;
  for (const SwarmRobotRecord& rec : r.run.robots) failures += rec.failedAt >= 0 ? 1 : 0;
  EXPECT_EQ(failedStates, failures);
}

TEST(RobotLogTest, TheSameSeedGivesTheSameRobotTraffic) {
  const support::ScratchDir scratch("robot_log");
  const LoggedRun a = runLogged(scratch.path() / "a.lcm", "wall", crowded(), 5);
  const LoggedRun b = runLogged(scratch.path() / "b.lcm", "wall", crowded(), 5);
  std::vector<std::vector<uint8_t>> ra, rb;
  for (const LoggedEvent& e : a.events) {
    if (isRobotChannel(e.channel)) ra.push_back(e.data);
  }
  for (const LoggedEvent& e : b.events) {
    if (isRobotChannel(e.channel)) rb.push_back(e.data);
  }
  EXPECT_GT(ra.size(), 100u);
  EXPECT_EQ(ra, rb);
}

TEST(RobotLogTest, ReplayCheckCatchesAChangedRouteCell) {
  const support::ScratchDir scratch("robot_log");
  const fs::path path = scratch.path() / "events.lcm";
  const LoggedRun r = runLogged(path, "wall", crowded(), 4);
  ReplayOptions check;
  check.check = true;
  const LogReplay clean = replayLogFile(path.string(), check);
  EXPECT_TRUE(clean.robots.problems().empty()) << clean.robots.problems().front();
  EXPECT_GT(clean.robots.routes(), 0);
  EXPECT_EQ(clean.robots.robots(), r.run.robots.size());

  // One cell of one long route moved by a cell sideways: it no longer follows on.
  const fs::path changed = scratch.path() / "changed.lcm";
  {
    EventLogWriter out(changed.string());
    bool done = false;
    for (const LoggedEvent& e : r.events) {
      if (!done && e.channel == channels::kRobotRoute) {
        auto route = std::get<RobotRoute>(decodeMessage(e.channel, e.data));
        if (route.cells.size() >= 4) {
          route.cells[2].x += 1;
          out.write(e.timestamp, Message{route});
          done = true;
          continue;
        }
      }
      out.write(e.timestamp, e.channel, e.data);
    }
    ASSERT_TRUE(done);
  }
  const LogReplay bad = replayLogFile(changed.string(), check);
  ASSERT_FALSE(bad.robots.problems().empty());
  EXPECT_NE(bad.robots.problems().front().find("not face neighbours"), std::string::npos)
      << bad.robots.problems().front();
}

TEST(RobotLogTest, TheLiveBusCarriesWhatTheLogHolds) {
  const support::ScratchDir scratch("robot_log");
  MessageBus live("memq://");
  std::vector<std::vector<uint8_t>> received;
  for (const std::string_view channel : {channels::kRobotState, channels::kRobotRoute}) {
    live.subscribe(channel, [&received](const Delivery& d) {
      ASSERT_NE(d.message, nullptr) << d.error;
      received.emplace_back(d.bytes.begin(), d.bytes.end());
    });
  }
  SwarmConfig c;
  c.robots = 5;
  const LoggedRun r = runLogged(scratch.path() / "events.lcm", "wall", c, 6, &live);
  live.drain();
  std::vector<std::vector<uint8_t>> logged;
  for (const LoggedEvent& e : r.events) {
    if (isRobotChannel(e.channel)) logged.push_back(e.data);
  }
  EXPECT_GT(logged.size(), 20u);
  EXPECT_EQ(received, logged);
}

TEST(RobotLogTest, TheCommandPublishesLiveAndReplayChecksTheTraffic) {
  const support::ScratchDir scratch("robot_log");
  const fs::path run = scratch.path() / "run";
  const auto bad = support::runProgram(
      "swarm --shape wall --robots 3 -q --lcm-url nowhere --out " + run.string(), scratch.path());
  EXPECT_EQ(bad.code, 2);
  EXPECT_NE(bad.err.find("--lcm-url \"nowhere\""), std::string::npos) << bad.err;
  ASSERT_EQ(support::runProgram(
                "swarm --shape wall --robots 5 -q --lcm-url memq:// --out " + run.string(),
                scratch.path())
                .code,
            0);
  const auto replay =
      support::runProgram("replay --check " + run.string() + "/events.lcm", scratch.path());
  EXPECT_EQ(replay.code, 0) << replay.err;
  EXPECT_NE(replay.out.find("robots: 5 robots"), std::string::npos) << replay.out;
  EXPECT_NE(replay.out.find(" 0 inconsistencies"), std::string::npos) << replay.out;
}

TEST(RobotLogTest, RouteMessagesRoundTrip) {
  const RobotRoute route{7,    "robot-2", RobotRoute::Kind::kRoute, RobotRoute::Reason::kToSite,
                         true, {1, 2, 3}, {{0, 0, 0}, {1, 0, 0}},   {7, 7}};
  EXPECT_EQ(std::get<RobotRoute>(decodeMessage(channels::kRobotRoute, encodeMessage(route))),
            route);
  EXPECT_EQ(channelOf(Message{route}), channels::kRobotRoute);
  RobotRoute end = route;
  end.kind = RobotRoute::Kind::kEnd;  // two cells: not an end
  EXPECT_THROW(decodeMessage(channels::kRobotRoute, encodeMessage(end)), Error);
  EXPECT_STREQ(robotModeName(RobotMode::kBackingOff), "backing off");
  EXPECT_STREQ(robotModeName(RobotMode::kReplaced), "replaced");
  EXPECT_TRUE(onLattice(RobotMode::kFailed));
  EXPECT_FALSE(onLattice(RobotMode::kWaiting));
}

}  // namespace
}  // namespace swarmbuild
