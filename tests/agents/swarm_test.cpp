// The swarm (DESIGN.md section 4): one scenario per feature, checked independently of the
// simulator's own counters: every deposit replayed by the reference rules, two robots never in
// one cell (ClimbableSpace aborts on it), the event log replayed by the planner.
#include "agents/swarm.hpp"
#include "tests/support/validation.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/expect_each.hpp"
#include "tests/support/logged_swarm.hpp"
#include "tests/support/reference_rules.hpp"
#include "world/bus/event_log.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <string>
#include <tuple>

namespace swarmbuild {
namespace {

ShapeMap builtin(const char* name) { return loadBuiltinShape(*findBuiltinShape(name)); }

SamplingPlanner planner(SiteSafety safety = SiteSafety::kJoint) {
  return SamplingPlanner({40, 4, SiteHeuristic::kQuickest, 1, safety},
                         AttachmentRates::experimental());
}

void expectSafe(const ShapeMap& shape, const SwarmRun& run) {
  EXPECT_EQ(run.deadStates, 0) << run.deadWitness;
  EXPECT_EQ(run.invalidPlacements, 0);
  EXPECT_EQ(reference::illegalPlacements(shape, run.placements), 0);
  EXPECT_TRUE(run.complete || run.stopReason == StopReason::kNoRobotLeft)
      << toString(run.stopReason);
}

// runSwarm from nothing built, expected to complete the whole of `shape` and to stay safe.
SwarmRun expectBuilds(const ShapeMap& shape, const SwarmConfig& c, uint64_t seed) {
  SwarmRun run = runSwarm(AssemblyState(shape), planner(), c, seed);
  EXPECT_TRUE(run.complete) << toString(run.stopReason);
  expectSafe(shape, run);
  return run;
}

// The same deposits, in the same order, at the same times, by the same robots.
void expectSamePlacements(const SwarmRun& a, const SwarmRun& b) {
  support::expectEach(a.placements, b.placements,
                      [](const auto& p) { return std::tie(p.cell, p.t, p.robot); });
}

TEST(SwarmTest, TenRobotsBuildTheWall) {
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 10;
  const SwarmRun run = expectBuilds(shape, c, 1);
  EXPECT_EQ(run.placements.size(), shape.size());
  int deposits = 0;
  for (const SwarmRobotRecord& r : run.robots) deposits += r.deposits;
  EXPECT_EQ(deposits, static_cast<int>(shape.size()));
  EXPECT_GT(run.motionPlans, 0);
}

TEST(SwarmTest, OneRobotBuildsTheArchAlone) {
  const ShapeMap shape = builtin("arch");
  SwarmConfig c;
  c.robots = 1;
  expectBuilds(shape, c, 2);
}

TEST(SwarmTest, LossAndDelayOnEveryLink) {
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 20;
  c.messageLoss = 0.5;
  c.messageDelay = 10;
  c.reportLoss = 0.4;
  c.reportDelay = 5;
  const SwarmRun run = expectBuilds(shape, c, 3);
  EXPECT_GT(run.messagesLost, 0);
}

TEST(SwarmTest, StalledRobotsStayAsObstaclesAndTheRestCarryOn) {
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 12;
  c.robotFailureRate = 10;  // lifetimes of six minutes
  c.failureMode = FailureMode::kStall;
  const SwarmRun run = runSwarm(AssemblyState(shape), planner(), c, 4);
  expectSafe(shape, run);
  int failed = 0;
  for (const SwarmRobotRecord& r : run.robots) failed += r.failedAt >= 0 ? 1 : 0;
  EXPECT_GT(failed, 0);
}

TEST(SwarmTest, VanishedRobotsAreReplaced) {
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 4;
  c.robotFailureRate = 6;
  c.failureMode = FailureMode::kVanish;
  c.replaceAfterSeconds = 30;
  const SwarmRun run = expectBuilds(shape, c, 5);
  EXPECT_GT(run.robots.size(), 4u);
}

TEST(SwarmTest, WhenEveryRobotFailsItStopsLive) {
  const ShapeMap shape = builtin("hand");
  SwarmConfig c;
  c.robots = 3;
  c.robotFailureRate = 30;  // two minutes each
  const support::LoggedSwarm logged =
      support::runSwarmLogged(AssemblyState(shape), planner(), c, 6);
  const SwarmRun& run = logged.run;
  EXPECT_FALSE(run.complete);
  EXPECT_EQ(run.stopReason, StopReason::kNoRobotLeft);
  EXPECT_TRUE(run.finalLive);
  expectSafe(shape, run);
  // Each failure is in the log, as a fault event.
  int faults = 0;
  for (const LoggedEvent& e : logged.events) faults += e.channel == channels::kFault ? 1 : 0;
  EXPECT_EQ(faults, 3);
}

TEST(SwarmTest, CrowdsRePlanAroundEachOther) {
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 60;
  c.depots = 1;  // everyone through one door
  const SwarmRun run = expectBuilds(shape, c, 7);
  int replans = 0;
  for (const SwarmRobotRecord& r : run.robots) replans += r.replans;
  EXPECT_GT(replans, 0) << "a crowd at one depot should block routes";
  EXPECT_GT(run.maxRobotsOnLattice, 1);
}

TEST(SwarmTest, GlobalCachesAndLocalCachesBothFinish) {
  const ShapeMap shape = builtin("arch");
  SwarmConfig local, global;
  local.robots = global.robots = 10;
  global.cacheRadius = -1;
  expectBuilds(shape, local, 8);
  expectBuilds(shape, global, 8);
}

TEST(SwarmTest, SameSeedSamePlacementsAndSameLog) {
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 15;
  c.messageLoss = 0.2;
  auto once = [&](uint64_t seed) {
    return support::runSwarmLogged(AssemblyState(shape), planner(), c, seed);
  };
  const support::LoggedSwarm a = once(9), b = once(9), other = once(10);
  expectSamePlacements(a.run, b.run);
  bool differs = false;
  for (std::size_t i = 0; i < std::min(a.run.placements.size(), other.run.placements.size()); ++i) {
    differs |= other.run.placements[i].t != a.run.placements[i].t;
  }
  EXPECT_TRUE(differs);
  EXPECT_EQ(a.bytes, b.bytes);
  support::expectReplaysExactly(a);
}

TEST(SwarmTest, ThePapersSitesCanKillTheSwarm) {
  const ShapeMap shape = builtin("wall");
  int dead = 0;
  for (uint64_t seed = 1; seed <= 4; ++seed) {
    SwarmConfig c;
    c.robots = 30;
    c.cacheRadius = -1;
    c.controller = "nearest";  // every robot out at once: the most deposits in parallel
    const SwarmRun run = runSwarm(AssemblyState(shape), planner(SiteSafety::kNone), c, seed);
    dead += run.deadStates;
  }
  EXPECT_GE(dead, 1);
}

TEST(SwarmTest, RejectsBadConfig) {
  EXPECT_EQ(support::refusal<SwarmConfig>("cache-radius", 1),
            "--cache-radius 1: expected 2 or more cells (a robot next to a site must read it), "
            "or -1 for every site");
  EXPECT_EQ(support::refusal<SwarmConfig>("cache-radius", -1), "no error");
  EXPECT_EQ(support::refusal<SwarmConfig>("report-loss", 1.5),
            "--report-loss 1.5: expected a probability in [0, 1)");
  EXPECT_EQ(support::refusal<SwarmConfig>("depots", -1),
            "--depots -1: expected at least 1, or 0 for automatic");
  EXPECT_EQ(support::refusal<SwarmConfig>("margin", -2),
            "--margin -2: expected cells 0 to 1024, or -1 for automatic");
  EXPECT_EQ(support::refusal<SwarmConfig>("robots-per-site", 0),
            "--robots-per-site 0: expected more than 0 and at most 10000 robots");
  EXPECT_EQ(support::refusal<SwarmConfig>("mark-life", 0),
            "--mark-life 0: expected a positive number of seconds");
  EXPECT_EQ(parseFailureMode("vanish"), FailureMode::kVanish);
  EXPECT_THROW(parseFailureMode("explode"), Error);
}

// Both robot controllers, on a small and a large shape: every deposit legal by the reference
// rules, no dead state, complete, and the same seed gives the same placements and log bytes.
class ControllerTest : public ::testing::TestWithParam<std::tuple<const char*, const char*>> {};

TEST_P(ControllerTest, BuildsLegallyLiveAndRepeatably) {
  const auto [controller, shapeName] = GetParam();
  const ShapeMap shape = builtin(shapeName);
  SwarmConfig c;
  c.robots = 30;
  c.controller = controller;
  const support::LoggedSwarm logA = support::runSwarmLogged(AssemblyState(shape), planner(), c, 4);
  const support::LoggedSwarm logB = support::runSwarmLogged(AssemblyState(shape), planner(), c, 4);
  const SwarmRun& a = logA.run;
  EXPECT_TRUE(a.complete) << toString(a.stopReason);
  expectSafe(shape, a);
  EXPECT_TRUE(a.finalLive);
  expectSamePlacements(a, logB.run);
  EXPECT_GT(logA.bytes.size(), 1000u);
  EXPECT_EQ(logA.bytes, logB.bytes);
}

INSTANTIATE_TEST_SUITE_P(Controllers, ControllerTest,
                         ::testing::Combine(::testing::Values("waiting", "nearest", "oldest"),
                                            ::testing::Values("wall", "hand")),
                         [](const auto& run) {
                           return std::string(std::get<0>(run.param)) + "_" +
                                  std::get<1>(run.param);
                         });

TEST(ControllerTest, TheTwoControllersBuildDifferently) {
  // The flag changes the behaviour: the same seed, another controller, other placements.
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 30;
  c.controller = "nearest";
  const SwarmRun nearest = runSwarm(AssemblyState(shape), planner(), c, 4);
  c.controller = "oldest";
  const SwarmRun oldest = runSwarm(AssemblyState(shape), planner(), c, 4);
  ASSERT_TRUE(nearest.complete && oldest.complete);
  bool differs = false;
  for (std::size_t i = 0; i < nearest.placements.size(); ++i) {
    differs |= nearest.placements[i].t != oldest.placements[i].t ||
               nearest.placements[i].robot != oldest.placements[i].robot;
  }
  EXPECT_TRUE(differs);
}

// Many more robots than sites: with the default controller ("waiting") robots wait in their
// depots, fewer are on the lattice at once than with "nearest", and the run completes, legal and
// live; the same seed gives the same placements and log bytes, and the log replays exactly.
TEST(WaitingTest, ManyMoreRobotsThanSitesWaitInTheirDepotsAndTheRunCompletes) {
  const ShapeMap shape = builtin("wall");  // 32 cubes, a few sites at a time
  SwarmConfig c;
  c.robots = 200;
  ASSERT_EQ(c.controller, "waiting");  // the default
  const support::LoggedSwarm logA = support::runSwarmLogged(AssemblyState(shape), planner(), c, 11);
  const SwarmRun& a = logA.run;
  EXPECT_TRUE(a.complete) << toString(a.stopReason);
  EXPECT_TRUE(a.finalLive);
  expectSafe(shape, a);
  EXPECT_EQ(a.placements.size(), shape.size());
  EXPECT_GT(a.depotWaits, 0);
  int64_t waits = 0;
  for (const SwarmRobotRecord& r : a.robots) waits += r.depotWaits;
  EXPECT_EQ(waits, a.depotWaits);

  SwarmConfig n = c;
  n.controller = "nearest";
  n.margin = c.marginInForce();  // the same work area
  const SwarmRun nearest = runSwarm(AssemblyState(shape), planner(), n, 11);
  EXPECT_EQ(nearest.depotWaits, 0);
  EXPECT_LT(a.maxRobotsOnLattice, nearest.maxRobotsOnLattice);

  const support::LoggedSwarm logB = support::runSwarmLogged(AssemblyState(shape), planner(), c, 11);
  expectSamePlacements(a, logB.run);
  EXPECT_EQ(a.depotWaits, logB.run.depotWaits);
  EXPECT_EQ(logA.bytes, logB.bytes);
  support::expectReplaysExactly(logA);
}

// With a re-plan window the planner answers the reports that arrive in it with one plan:
// fewer plans than placements, site sets at least a window apart, some plans after several
// reports; the run stays complete, legal and live, and the log replays exactly.
TEST(ReplanWindowTest, TheReportsOfAWindowArePlannedForOnceAndTheRunStaysSafe) {
  const ShapeMap shape = builtin("wall");
  SwarmConfig c;
  c.robots = 200;
  c.replanWindowSeconds = 5;
  const support::LoggedSwarm logged =
      support::runSwarmLogged(AssemblyState(shape), planner(), c, 11);
  const SwarmRun& run = logged.run;
  EXPECT_TRUE(run.complete) << toString(run.stopReason);
  EXPECT_TRUE(run.finalLive);
  expectSafe(shape, run);
  support::expectReplaysExactly(logged);

  SimTime previous = -1;
  int reportsSince = 0, mostReportsPerPlan = 0, siteSets = 0;
  for (const LoggedEvent& e : logged.events) {
    if (e.channel == channels::kPlacement) ++reportsSince;
    if (e.channel != channels::kSites) continue;
    if (previous >= 0) {
      EXPECT_GE(e.timestamp - previous, fromSeconds(5)) << "site set " << siteSets;
    }
    previous = e.timestamp;
    mostReportsPerPlan = std::max(mostReportsPerPlan, reportsSince);
    reportsSince = 0;
    ++siteSets;
  }
  EXPECT_GT(mostReportsPerPlan, 1) << "no plan answered two reports: the test shows nothing";
  EXPECT_LT(siteSets, static_cast<int>(run.placements.size()));

  SwarmConfig eachReport = c;
  eachReport.replanWindowSeconds = 0;
  const SwarmRun once = runSwarm(AssemblyState(shape), planner(), eachReport, 11);
  EXPECT_LT(run.plans, once.plans);
}

TEST(WaitingTest, TheAutomaticMarginStopsGrowingWithTheWaitingController) {
  SwarmConfig c;
  c.robots = 1000;
  EXPECT_EQ(c.marginInForce(), 5);  // as for 100 robots: at most a share of them is out
  c.controller = "nearest";
  EXPECT_EQ(c.marginInForce(), 16);  // ceil(sqrt(1000) / 2): every robot may be out
  c.margin = 7;
  EXPECT_EQ(c.marginInForce(), 7);
}

TEST(ControllerTest, AnUnknownControllerIsRefusedByName) {
  SwarmConfig c;
  c.controller = "greedy";
  try {
    c.validate();
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--controller greedy: expected waiting, nearest or oldest");
  }
}

}  // namespace
}  // namespace swarmbuild
