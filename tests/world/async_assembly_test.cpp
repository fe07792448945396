// The asynchronous deposit model: many robots, lossy and delayed links, failures. With joint
// site safety every run completes (or stops for want of robots) without a dead state, and
// every deposit is legal when replayed independently; with the paper's choice it goes dead.
#include "world/async_assembly.hpp"
#include "tests/support/validation.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/reference_rules.hpp"
#include "world/event_queue.hpp"

#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarmbuild {
namespace {

ShapeMap builtin(const char* name) { return loadBuiltinShape(*findBuiltinShape(name)); }

SamplingPlanner planner(SiteSafety safety, int sites = 4) {
  return SamplingPlanner({40, sites, SiteHeuristic::kQuickest, 1, safety},
                         AttachmentRates::experimental());
}

TEST(EventQueueTest, RunsByTimeThenBySchedulingOrder) {
  EventQueue dut;
  std::string order;
  dut.at(20, [&] { order += "c"; });
  dut.at(10, [&] { order += "a"; });
  dut.at(10, [&] {
    order += "b";
    dut.after(0, [&] { order += "b2"; });  // same time, scheduled later: runs after "b"
  });
  dut.at(5, [&] { order += "0"; });
  while (dut.step()) {
  }
  EXPECT_EQ(order, "0abb2c");
  EXPECT_EQ(dut.now(), 20);
  EXPECT_EQ(dut.processed(), 5u);
}

TEST(AsyncAssemblyTest, ManyRobotsLossAndDelayCompleteWithoutADeadState) {
  const ShapeMap shape = builtin("wall");
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    AsyncConfig c;
    c.robots = 50;
    c.tripSeconds = 10;
    c.messageDelay = 5;
    c.messageLoss = 0.4;
    c.duplication = 0.2;
    const AsyncRun run =
        runAsyncAssembly(AssemblyState(shape), planner(SiteSafety::kJoint), c, seed);
    EXPECT_TRUE(run.complete) << "seed " << seed << ": " << toString(run.stopReason);
    EXPECT_EQ(run.deadStates, 0) << run.deadWitness;
    EXPECT_EQ(run.invalidPlacements, 0);
    EXPECT_EQ(reference::illegalPlacements(shape, run.placements), 0);
    EXPECT_GT(run.messagesLost, 0);
    EXPECT_GT(run.messagesDuplicated, 0);
    EXPECT_GT(run.counters.duplicate, 0) << "retries and duplicates reach the planner";
    EXPECT_EQ(run.counters.conflict, 0);
  }
}

TEST(AsyncAssemblyTest, ThePapersSitesGoDeadUnderTheSameConditions) {
  const ShapeMap shape = builtin("wall");
  int dead = 0;
  for (uint64_t seed = 1; seed <= 6; ++seed) {
    AsyncConfig c;
    c.robots = 50;
    c.tripSeconds = 10;
    c.messageDelay = 5;
    const AsyncRun run =
        runAsyncAssembly(AssemblyState(shape), planner(SiteSafety::kNone), c, seed);
    if (run.deadStates > 0) {
      ++dead;
      EXPECT_FALSE(run.complete);
      EXPECT_FALSE(run.deadWitness.empty());
    }
  }
  EXPECT_GE(dead, 5);
}

TEST(AsyncAssemblyTest, TheHandWithAThousandRobots) {
  AsyncConfig c;
  c.robots = 1000;
  c.messageDelay = 2;
  c.messageLoss = 0.2;
  const ShapeMap shape = builtin("hand");
  const AsyncRun run = runAsyncAssembly(AssemblyState(shape), planner(SiteSafety::kJoint), c, 3);
  EXPECT_TRUE(run.complete) << toString(run.stopReason);
  EXPECT_EQ(run.deadStates, 0);
  EXPECT_EQ(reference::illegalPlacements(shape, run.placements), 0);
  EXPECT_GT(run.maxOutstanding, 4) << "sites accumulate beyond N when robots are many";
}

TEST(AsyncAssemblyTest, WhenEveryRobotFailsTheStateStaysLive) {
  AsyncConfig c;
  c.robots = 5;
  c.robotFailureRate = 20;  // lifetimes of about 3 minutes
  const AsyncRun run =
      runAsyncAssembly(AssemblyState(builtin("hand")), planner(SiteSafety::kJoint), c, 4);
  EXPECT_FALSE(run.complete);
  EXPECT_EQ(run.stopReason, StopReason::kNoRobotLeft);
  EXPECT_EQ(run.deadStates, 0);
  EXPECT_TRUE(run.finalLive);
  for (const RobotRecord& r : run.robots) EXPECT_GE(r.failedAt, 0);
}

TEST(AsyncAssemblyTest, ReplacedRobotsFinishTheJob) {
  AsyncConfig c;
  c.robots = 5;
  c.robotFailureRate = 20;
  c.replaceAfterSeconds = 60;
  const AsyncRun run =
      runAsyncAssembly(AssemblyState(builtin("wall")), planner(SiteSafety::kJoint), c, 4);
  EXPECT_TRUE(run.complete) << toString(run.stopReason);
  EXPECT_GT(run.robots.size(), 5u);
  EXPECT_EQ(run.deadStates, 0);
}

TEST(AsyncAssemblyTest, SameSeedSameRunAndSameMessages) {
  AsyncConfig c;
  c.robots = 30;
  c.messageLoss = 0.3;
  c.messageDelay = 3;
  auto once = [&](uint64_t seed, std::vector<std::string>& messages) {
    return runAsyncAssembly(
        AssemblyState(builtin("arch")), planner(SiteSafety::kJoint), c, seed,
        [&messages](SimTime t, const Message& m) {
          messages.push_back(std::to_string(t) + ":" + std::to_string(m.index()));
        });
  };
  std::vector<std::string> m1, m2, m3;
  const AsyncRun a = once(9, m1), b = once(9, m2), other = once(10, m3);
  ASSERT_EQ(a.placements.size(), b.placements.size());
  for (std::size_t i = 0; i < a.placements.size(); ++i) {
    EXPECT_EQ(a.placements[i].cell, b.placements[i].cell);
    EXPECT_EQ(a.placements[i].t, b.placements[i].t);
    EXPECT_EQ(a.placements[i].robot, b.placements[i].robot);
  }
  EXPECT_EQ(m1, m2);
  EXPECT_NE(m1, m3);
}

TEST(AsyncAssemblyTest, RejectsBadConfig) {
  EXPECT_EQ(support::refusal<AsyncConfig>("robots", 0), "--robots 0: expected 1 to 100000");
  EXPECT_EQ(support::refusal<AsyncConfig>("message-loss", 1),
            "--message-loss 1: expected a probability in [0, 1)");
  EXPECT_EQ(support::refusal<AsyncConfig>("lease", -2),
            "--lease -2: expected a positive number of seconds");
  EXPECT_EQ(support::refusal<AsyncConfig>("robot-failure-rate", -1),
            "--robot-failure-rate -1: expected failures per robot-hour >= 0");
}

}  // namespace
}  // namespace swarmbuild
