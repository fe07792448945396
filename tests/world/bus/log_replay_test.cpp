// Logged runs: an OnlineAssembly run's log replays with every site set reproduced, the same
// seed gives the same bytes, and a log that was tampered with or cut is caught.
#include "world/bus/log_replay.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/expect_each.hpp"
#include "tests/support/scratch_dir.hpp"
#include "world/arrival_model.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/message_codec.hpp"
#include "world/online_assembly.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <string>
#include <tuple>
#include <vector>

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;

ShapeMap builtin(std::string_view name) { return loadBuiltinShape(*findBuiltinShape(name)); }

struct LoggedRun {
  AssemblyRun run;
  std::vector<LoggedEvent> events;
};

// An OnlineAssembly run, its log kept in memory as the event log would hold it.
LoggedRun assembleLogged(AssemblyState state, uint64_t seed,
                         const std::vector<ScheduledChange>& changes = {},
                         const std::string& startCensus = "") {
  LoggedRun out;
  AssemblyWatch watch;
  watch.onMessage = [&out](SimTime t, const Message& m) {
    LoggedEvent e;
    e.eventNumber = static_cast<int64_t>(out.events.size());
    e.timestamp = t;
    e.channel = std::string(channelOf(m));
    e.data = encodeMessage(m);
    out.events.push_back(std::move(e));
  };
  watch.startCensusSource = startCensus;
  GillespieArrivals arrivals;
  PlannerConfig config;
  config.threads = 1;
  OnlineAssembly dut(std::move(state), SamplingPlanner(config, AttachmentRates::experimental()),
                     AttachmentRates::experimental(), arrivals, seed);
  for (const ScheduledChange& c : changes) dut.schedule(c);
  out.run = dut.run(watch);
  return out;
}

LogReplay replay(const std::vector<LoggedEvent>& events, bool check = true,
                 std::optional<SimTime> until = std::nullopt) {
  ReplayOptions options;
  options.check = check;
  options.until = until;
  options.threads = 1;
  return replayLog(events, "test.lcm", options);
}

std::string replayError(const std::vector<LoggedEvent>& events) {
  try {
    replay(events);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// The same placements, stages and target changes, field by field, and the same outcome.
void expectSameRun(const AssemblyRun& got, const AssemblyRun& expected) {
  support::expectEach(got.placements, expected.placements, [](const auto& p) {
    return std::tie(p.step, p.t, p.cell, p.configuration, p.stage);
  });
  support::expectEach(got.stages, expected.stages, [](const auto& s) {
    return std::tie(s.t, s.sitesFound, s.estimate.expected);
  });
  EXPECT_EQ(got.complete, expected.complete);
  EXPECT_EQ(got.stuck, expected.stuck);
  EXPECT_EQ(got.totalTime, expected.totalTime);
  EXPECT_EQ(got.configurationCounts, expected.configurationCounts);
  EXPECT_EQ(got.finalTarget, expected.finalTarget);
  support::expectEach(got.changes, expected.changes, [](const auto& c) {
    return std::tie(c.accepted, c.kind, c.atPlacement, c.t);
  });
}

TEST(LogReplayTest, AnAssembleLogReplaysWithEverySiteSetReproduced) {
  for (const char* name : {"wall", "arch", "vault"}) {
    SCOPED_TRACE(name);
    const LoggedRun logged = assembleLogged(AssemblyState(builtin(name)), 3);
    ASSERT_TRUE(logged.run.complete);
    const LogReplay r = replay(logged.events);
    EXPECT_TRUE(r.mismatches.empty()) << r.mismatches.front();
    EXPECT_EQ(r.checkedSiteSets, static_cast<int64_t>(logged.run.stages.size()));
    EXPECT_EQ(r.events, static_cast<int64_t>(logged.events.size()));
    expectSameRun(r.node->history(), logged.run);
    const ReportCounters& c = r.node->counters();
    EXPECT_EQ(c.received, static_cast<int64_t>(logged.run.placements.size()));
    EXPECT_EQ(c.applied, c.received);
    EXPECT_EQ(c.conflict + c.duplicate + c.offSite + c.notInTarget + c.alreadyFull, 0);
    // Without --check, the logged site sets are taken as they are: the same history.
    expectSameRun(replay(logged.events, false).node->history(), logged.run);
  }
}

TEST(LogReplayTest, APlanarLogSaysItsWorldAndReplaysInIt) {
  // A planar run's log opens with its world record; replay plans in that world and reproduces
  // every site set. Without the record it would plan in 3-D, and the frame's post, reachable
  // from above there, shows up in the replayed site sets where the run had none.
  for (const char* name : {"frame_post", "comb"}) {
    SCOPED_TRACE(name);
    const LoggedRun logged = assembleLogged(AssemblyState(builtin(name), LatticeWorld::kPlanar), 4);
    ASSERT_TRUE(logged.run.complete);
    ASSERT_FALSE(logged.events.empty());
    EXPECT_EQ(logged.events.front().channel, channels::kWorld);
    const LogReplay r = replay(logged.events);
    EXPECT_TRUE(r.mismatches.empty()) << r.mismatches.front();
    EXPECT_EQ(r.node->state().world(), LatticeWorld::kPlanar);
    EXPECT_EQ(r.checkedSiteSets, static_cast<int64_t>(logged.run.stages.size()));
    expectSameRun(r.node->history(), logged.run);
    const ReportCounters& c = r.node->counters();
    EXPECT_EQ(c.applied, static_cast<int64_t>(logged.run.placements.size()));
    EXPECT_EQ(c.conflict, 0);
  }
  const LoggedRun logged =
      assembleLogged(AssemblyState(builtin("frame_post"), LatticeWorld::kPlanar), 4);
  std::vector<LoggedEvent> withoutWorld(logged.events.begin() + 1, logged.events.end());
  const LogReplay r = replay(withoutWorld);
  EXPECT_EQ(r.node->state().world(), LatticeWorld::k3d);
  EXPECT_FALSE(r.mismatches.empty()) << "a 3-D replay of a planar run reproduced it";
}

TEST(LogReplayTest, A3dLogHasNoWorldRecord) {
  const LoggedRun logged = assembleLogged(AssemblyState(builtin("wall")), 2);
  for (const LoggedEvent& e : logged.events) EXPECT_NE(e.channel, channels::kWorld);
}

TEST(LogReplayTest, OnlineChangesAndAStartStateAreInTheLog) {
  const ShapeMap small({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "small");
  const ShapeMap wall = builtin("wall");
  const ShapeMap elsewhere({{20, 20, 0}}, "elsewhere");
  const AttachmentRates slow{"slow", {50, 60, 70}};
  const std::vector<ScheduledChange> changes = {
      {2, wall, std::nullopt}, {5, elsewhere, std::nullopt}, {8, std::nullopt, slow}};
  const LoggedRun logged =
      assembleLogged(AssemblyState(small, {{0, 0, 0}}), 5, changes, "start.xyz");
  ASSERT_TRUE(logged.run.complete);
  ASSERT_EQ(logged.run.changes.size(), 3u);
  EXPECT_FALSE(logged.run.changes[1].accepted);
  const LogReplay r = replay(logged.events);
  EXPECT_TRUE(r.mismatches.empty()) << r.mismatches.front();
  expectSameRun(r.node->history(), logged.run);
  EXPECT_EQ(r.startCensusSource, "start.xyz");
  EXPECT_EQ(r.initiallyAssembled, 1u);
  EXPECT_EQ(r.initialTarget, "small");
  EXPECT_EQ(r.node->targetVersion(), 1);
  EXPECT_EQ(r.node->planner().rates().name, "slow");
  ASSERT_TRUE(r.lastStatus);
  EXPECT_EQ(r.lastStatus->state, NodeState::kComplete);
  EXPECT_EQ(r.lastStatus->changesRefused, 1);
}

TEST(LogReplayTest, ADeadStateIsLoggedAndReplayed) {
  const ShapeMap row({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "row");
  const LoggedRun logged = assembleLogged(AssemblyState(row, {{0, 0, 0}, {2, 0, 0}}), 1);
  ASSERT_TRUE(logged.run.stuck);
  const LogReplay r = replay(logged.events);
  EXPECT_TRUE(r.mismatches.empty()) << r.mismatches.front();
  EXPECT_TRUE(r.node->dead());
  EXPECT_EQ(r.lastStatus->state, NodeState::kDead);
}

TEST(LogReplayTest, SameSeedSameLogBytes) {
  const support::ScratchDir scratch("replay_bytes");
  const fs::path& dir = scratch.path();
  const auto write = [&](uint64_t seed, const std::string& name) {
    EventLogWriter log((dir / name).string());
    GillespieArrivals arrivals;
    OnlineAssembly dut(AssemblyState(builtin("arch")),
                       SamplingPlanner({}, AttachmentRates::experimental()),
                       AttachmentRates::experimental(), arrivals, seed);
    dut.run({[&log](SimTime t, const Message& m) { log.write(t, m); }, {}, ""});
    log.flush();
    std::ifstream in(dir / name, std::ios::binary);
    return std::vector<char>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  };
  const std::vector<char> a = write(77, "a.lcm"), b = write(77, "b.lcm"), c = write(78, "c.lcm");
  EXPECT_GT(a.size(), 10000u);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(LogReplayTest, UntilStopsAtASimulatedTime) {
  const LoggedRun logged = assembleLogged(AssemblyState(builtin("wall")), 2);
  const SimTime t = logged.run.placements[9].t;
  const LogReplay r = replay(logged.events, true, t);
  EXPECT_TRUE(r.stoppedAtUntil);
  EXPECT_TRUE(r.mismatches.empty()) << r.mismatches.front();
  EXPECT_EQ(r.node->state().assembled().size(), 10u);
  EXPECT_EQ(r.node->now(), t);
  EXPECT_FALSE(r.node->state().complete());
  const LogReplay start = replay(logged.events, true, 0);
  EXPECT_EQ(start.node->state().assembled().size(), 0u);
}

TEST(LogReplayTest, ATamperedLogIsCaught) {
  const LoggedRun logged = assembleLogged(AssemblyState(builtin("wall")), 2);
  // A site set with one count changed: --check names the epoch and the field.
  std::vector<LoggedEvent> events = logged.events;
  int siteSets = 0;
  for (LoggedEvent& e : events) {
    if (e.channel != channels::kSites || ++siteSets != 6) continue;
    auto s = std::get<SiteSet>(decodeMessage(e.channel, e.data));
    s.sites[1].count += 1;
    e.data = encodeMessage(s);
  }
  const LogReplay r = replay(events);
  ASSERT_EQ(r.mismatches.size(), 1u);
  EXPECT_NE(r.mismatches[0].find("site set of epoch 5: site 1.count: logged"), std::string::npos)
      << r.mismatches[0];

  // A placement moved to another cell: the rules or the re-planned sites disagree.
  events = logged.events;
  for (LoggedEvent& e : events) {
    if (e.channel != channels::kPlacement) continue;
    auto p = std::get<PlacementReport>(decodeMessage(e.channel, e.data));
    if (p.seq != 4) continue;
    p.cell = {7, 0, 3};  // the top corner: nothing under it yet
    e.data = encodeMessage(p);
  }
  const LogReplay moved = replay(events);
  EXPECT_FALSE(moved.mismatches.empty());
  EXPECT_EQ(moved.node->counters().unsupported, 1);
}

TEST(LogReplayTest, LogsThatAreNotAPlannerRunGiveOneClearError) {
  const LoggedRun logged = assembleLogged(AssemblyState(builtin("wall")), 2);
  EXPECT_EQ(replayError({}),
            "test.lcm: no planner start record (a status with state starting on "
            "SWARMBUILD_STATUS): the log is empty");

  std::vector<LoggedEvent> noStart(logged.events.begin() + 3, logged.events.end());
  EXPECT_NE(replayError(noStart).find("comes before the planner's start records"),
            std::string::npos)
      << replayError(noStart);

  std::vector<LoggedEvent> gap = logged.events;
  int siteSets = 0;
  for (auto it = gap.begin(); it != gap.end(); ++it) {
    if (it->channel == channels::kSites && ++siteSets == 3) {
      gap.erase(it);
      break;
    }
  }
  EXPECT_NE(replayError(gap).find("site set of epoch 3, expected epoch 2"), std::string::npos)
      << replayError(gap);

  std::vector<LoggedEvent> junk = logged.events;
  junk[5].channel = std::string(channels::kSites);
  junk[5].data = {1, 2, 3, 4, 5, 6, 7, 8, 9};
  EXPECT_NE(replayError(junk).find("SWARMBUILD_SITES: not a swarmbuild_v1.site_set_t"),
            std::string::npos)
      << replayError(junk);

  std::vector<LoggedEvent> twice = logged.events;
  twice.insert(twice.begin() + 10, logged.events[0]);
  EXPECT_NE(replayError(twice).find("a second planner start in one log"), std::string::npos);

  // Events on other channels (other programs, robots) are passed over.
  std::vector<LoggedEvent> other = logged.events;
  other.insert(other.begin(), LoggedEvent{0, 0, "SOMEONE_ELSE", {1, 2}, 0});
  EXPECT_EQ(replay(other).ignored, 1);
}

}  // namespace
}  // namespace swarmbuild
