// Robots that stall on the lattice (agents/stall_rescue, PlannerNode::onFault): the planner
// never promotes a cell a dead robot stands in; a cell whose robot stays for good leaves the
// target with exactly the cells resting on it, and the rest is built; with rescue, the run
// completes; robots route round a dead one; the faults are in the log, which replays with
// every site set reproduced; the same seed gives the same log.
#include "agents/climbable_space.hpp"
#include "agents/motion_planner.hpp"
#include "agents/swarm.hpp"
#include "agents/work_area.hpp"
#include "maps/builtin_shapes.hpp"
#include "tests/support/logged_swarm.hpp"
#include "tests/support/reference_rules.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/message_codec.hpp"
#include "world/bus/planner_node.hpp"
#include "world/bus/robot_traffic.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <variant>
#include <vector>

namespace swarmbuild {
namespace {

using support::expectReplaysExactly;
using support::LoggedSwarm;
using support::runSwarmLogged;

SamplingPlanner planner() {
  return SamplingPlanner({40, 4, SiteHeuristic::kQuickest, 1, SiteSafety::kJoint},
                         AttachmentRates::experimental());
}

// A node with leases (the swarm's protocol) planning for `cells`.
PlannerNode node(const std::vector<Cell>& cells) {
  PlannerNode dut("planner", AssemblyState(ShapeMap(cells, "test")), planner(), 11);
  dut.setLease(fromSeconds(300));
  return dut;
}

bool promotes(const SiteSet& sites, Cell c) {
  return std::any_of(sites.sites.begin(), sites.sites.end(),
                     [c](const Candidate& s) { return s.cell == c; });
}

// Fills the node's first site, as a robot would, until nothing is promoted; returns the plans.
std::vector<SiteSet> buildWhatIsPromoted(PlannerNode& dut, int& seq) {
  std::vector<SiteSet> plans;
  for (;;) {
    const SiteSet sites = dut.plan();
    plans.push_back(sites);
    if (sites.status != PlanStatus::kOk || sites.sites.empty()) return plans;
    dut.onPlacement({dut.now() + 1, "robot", ++seq, sites.sites.front().cell, sites.epoch});
  }
}

std::vector<Cell> floor3x3() {
  std::vector<Cell> cells;
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) cells.push_back({x, y, 0});
  }
  return cells;
}

TEST(StallNodeTest, ACellWithADeadRobotIsNeverPromotedUntilTheRobotIsGone) {
  // The middle of a 3 x 3 floor: filling both of its x (or y) neighbours would shut it, so
  // the planner builds round it what stays completable, and waits.
  PlannerNode dut = node(floor3x3());
  const Cell middle{1, 1, 0};
  EXPECT_TRUE(dut.onFault({1, FaultKind::kRobotStalled, "robot-0", middle, "stall"}));
  EXPECT_EQ(dut.blockedCells(), std::vector<Cell>{middle});
  int seq = 0;
  const std::vector<SiteSet> blocked = buildWhatIsPromoted(dut, seq);
  for (const SiteSet& s : blocked) EXPECT_FALSE(promotes(s, middle)) << "epoch " << s.epoch;
  EXPECT_EQ(blocked.back().status, PlanStatus::kOk);  // waiting, not dead
  EXPECT_FALSE(dut.dead());
  EXPECT_FALSE(dut.state().complete());
  EXPECT_GE(dut.state().assembled().size(), 4u);

  EXPECT_TRUE(dut.onFault({dut.now() + 1, FaultKind::kRobotRecovered, "robot-0", middle, ""}));
  EXPECT_TRUE(dut.blockedCells().empty());
  EXPECT_TRUE(dut.needsPlan());
  buildWhatIsPromoted(dut, seq);
  EXPECT_TRUE(dut.state().complete());
  EXPECT_TRUE(dut.unbuildable().empty());
}

TEST(StallNodeTest, AnOutstandingSiteUnderADeadRobotIsNotRenewed) {
  PlannerNode dut = node(floor3x3());
  const SiteSet first = dut.plan();
  ASSERT_FALSE(first.sites.empty());
  const Cell site = first.sites.front().cell;
  dut.onFault({1, FaultKind::kRobotStalled, "robot-0", site, "stall"});
  ASSERT_TRUE(dut.needsPlan());
  const SiteSet next = dut.plan();
  EXPECT_FALSE(promotes(next, site));
  // It may still be filled once the robot is gone (an old lease): the planner keeps it.
  const std::vector<Cell>& out = dut.outstanding();
  EXPECT_NE(std::find(out.begin(), out.end(), site), out.end());
}

TEST(StallNodeTest, AnAbandonedCellLeavesTheTargetWithExactlyWhatRestsOnIt) {
  // A row of three with a column of two on its middle, and a cube beside the column's top
  // that rests on it alone.
  const std::vector<Cell> cells{{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {1, 0, 1}, {1, 0, 2}, {1, 1, 2}};
  PlannerNode dut = node(cells);
  dut.onFault({1, FaultKind::kRobotAbandoned, "robot-3", {1, 0, 0}, "stall"});
  EXPECT_EQ(dut.unbuildable(), (std::vector<Cell>{{1, 0, 0}, {1, 0, 1}, {1, 0, 2}, {1, 1, 2}}));
  EXPECT_EQ(dut.state().target().cells(), (std::vector<Cell>{{0, 0, 0}, {2, 0, 0}}));
  EXPECT_EQ(dut.targetVersion(), 1);
  int seq = 0;
  buildWhatIsPromoted(dut, seq);
  EXPECT_TRUE(dut.state().complete());
  EXPECT_EQ(dut.history().changes.size(), 1u);
  EXPECT_TRUE(dut.history().changes.front().accepted);
}

TEST(StallNodeTest, WithTheMiddleGivenUpEveryOtherCellOfTheFloorIsBuilt) {
  // Both x neighbours of the middle may now be filled: nothing is held back for it.
  PlannerNode dut = node(floor3x3());
  dut.onFault({1, FaultKind::kRobotAbandoned, "robot-0", {1, 1, 0}, "stall"});
  EXPECT_EQ(dut.unbuildable(), (std::vector<Cell>{Cell{1, 1, 0}}));
  int seq = 0;
  buildWhatIsPromoted(dut, seq);
  EXPECT_TRUE(dut.state().complete());
  EXPECT_EQ(dut.state().assembled().size(), 8u);
}

TEST(StallNodeTest, FaultsElsewhereChangeNothingAndOtherKindsAreIgnored) {
  PlannerNode dut = node(floor3x3());
  dut.plan();
  EXPECT_TRUE(dut.onFault({1, FaultKind::kRobotAbandoned, "robot-0", {5, 5, 0}, "off target"}));
  EXPECT_FALSE(dut.needsPlan());
  EXPECT_TRUE(dut.unbuildable().empty());
  EXPECT_FALSE(dut.receive(Message{FaultEvent{2, FaultKind::kRobotFailed, "robot-1", {}, ""}}));
  EXPECT_FALSE(dut.receive(Message{FaultEvent{2, FaultKind::kDepositFailed, "robot-1", {}, ""}}));
}

TEST(StallRouteTest, RobotsRouteRoundADeadOne) {
  // A flat floor: the straight way from start to goal runs through the dead robot's cell.
  const ShapeMap target({{0, 0, 0}}, "dot");
  ClimbableSpace space(WorkArea::around(target, {4, 2}), std::vector<Cell>{});
  const Cell start{-3, 0, 0}, dead{0, 0, 0}, goal{3, 0, 0};
  space.setRobot(dead, true);
  space.setRobot(start, true);
  initOmplOnce(1);
  const MotionPlanner dut;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const MotionPlan plan = dut.plan(space, start, goal, seed);
    ASSERT_EQ(plan.status, MotionStatus::kExact);
    EXPECT_EQ(std::find(plan.cells.begin(), plan.cells.end(), dead), plan.cells.end());
    EXPECT_EQ(plan.cells.back(), goal);
  }
}

// --- The swarm. ---

// The swarm from the whole of `shape` unbuilt, its log replayed with every site set reproduced.
LoggedSwarm runWithLog(const ShapeMap& shape, const SwarmConfig& c, uint64_t seed) {
  LoggedSwarm out = runSwarmLogged(AssemblyState(shape), planner(), c, seed);
  expectReplaysExactly(out);
  return out;
}

SwarmConfig failingSwarm(double rescueAfter) {
  SwarmConfig c;
  c.robots = 12;
  c.robotFailureRate = 60;  // lifetimes of a minute: many die on the wall's cells
  c.failureMode = FailureMode::kStall;
  c.replaceAfterSeconds = 30;
  c.rescueAfterSeconds = rescueAfter;
  return c;
}

void expectLegal(const ShapeMap& shape, const SwarmRun& run) {
  EXPECT_EQ(run.deadStates, 0) << run.deadWitness;
  EXPECT_EQ(run.invalidPlacements, 0);
  EXPECT_EQ(reference::illegalPlacements(shape, run.placements), 0);
}

TEST(StallSwarmTest, WithRescueCellsUnderDeadRobotsArePlannedAroundAndTheRunCompletes) {
  const ShapeMap shape = loadBuiltinShape(*findBuiltinShape("wall"));
  int inTarget = 0, recoveries = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const LoggedSwarm r = runWithLog(shape, failingSwarm(60), seed);
    EXPECT_TRUE(r.run.complete) << toString(r.run.stopReason);
    expectLegal(shape, r.run);
    EXPECT_EQ(r.run.placements.size(), shape.size());
    EXPECT_TRUE(r.run.unbuildableCells.empty());
    // From each stall in an unfilled target cell to its rescue, no site set names the cell and
    // no cube is reported there.
    std::map<Cell, SimTime> blockedSince;
    std::set<Cell> built;
    int stalls = 0, recovered = 0;
    for (const LoggedEvent& e : r.events) {
      const Message m = decodeMessage(e.channel, e.data);
      if (const auto* f = std::get_if<FaultEvent>(&m)) {
        if (f->kind == FaultKind::kRobotStalled) {
          ++stalls;
          if (shape.contains(f->cell) && built.count(f->cell) == 0) {
            ++inTarget;
            blockedSince[f->cell] = f->utime;
          }
        } else if (f->kind == FaultKind::kRobotRecovered) {
          ++recovered;
          blockedSince.erase(f->cell);
        }
        EXPECT_NE(f->kind, FaultKind::kRobotAbandoned);
      } else if (const auto* p = std::get_if<PlacementReport>(&m)) {
        EXPECT_EQ(blockedSince.count(p->cell), 0u) << "a cube in " << toString(p->cell);
        built.insert(p->cell);
      } else if (const auto* s = std::get_if<SiteSet>(&m)) {
        for (const auto& [cell, since] : blockedSince) {
          EXPECT_FALSE(promotes(*s, cell))
              << "seed " << seed << ": epoch " << s->epoch << " promotes " << toString(cell);
        }
      }
    }
    EXPECT_EQ(recovered, r.run.robotsRescued);
    EXPECT_GE(stalls, recovered);
    recoveries += recovered;
  }
  EXPECT_GT(inTarget, 0) << "no robot stalled in an unfilled target cell: the test shows nothing";
  EXPECT_GT(recoveries, 0);
}

TEST(StallSwarmTest, WithoutRescueItReportsExactlyTheCellsUnderDeadRobotsAndBuildsTheRest) {
  const ShapeMap shape = loadBuiltinShape(*findBuiltinShape("wall"));
  const LoggedSwarm r = runWithLog(shape, failingSwarm(-1), 3);
  EXPECT_TRUE(r.run.complete) << toString(r.run.stopReason);
  expectLegal(shape, r.run);
  // The abandoned cells: unfilled target cells with a robot there for good.
  std::set<Cell> abandoned, built;
  for (const LoggedEvent& e : r.events) {
    const Message m = decodeMessage(e.channel, e.data);
    if (const auto* f = std::get_if<FaultEvent>(&m)) {
      EXPECT_NE(f->kind, FaultKind::kRobotStalled);
      if (f->kind == FaultKind::kRobotAbandoned && shape.contains(f->cell) &&
          built.count(f->cell) == 0) {
        abandoned.insert(f->cell);
      }
    } else if (const auto* p = std::get_if<PlacementReport>(&m)) {
      built.insert(p->cell);
    }
  }
  ASSERT_FALSE(abandoned.empty()) << "no robot stalled in an unfilled target cell";
  // Unbuildable: the abandoned cells and the target cells cut off from the ground by them.
  std::set<Cell> reached;
  std::vector<Cell> queue;
  for (const Cell& c : shape.cells()) {
    if (c.z == 0 && abandoned.count(c) == 0 && reached.insert(c).second) queue.push_back(c);
  }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    for (const Cell& d : kFaceOffsets) {
      const Cell n = queue[h] + d;
      if (shape.contains(n) && abandoned.count(n) == 0 && reached.insert(n).second) {
        queue.push_back(n);
      }
    }
  }
  std::set<Cell> expected;
  for (const Cell& c : shape.cells()) {
    if (reached.count(c) == 0) expected.insert(c);
  }
  const std::set<Cell> reported(r.run.unbuildableCells.begin(), r.run.unbuildableCells.end());
  EXPECT_EQ(reported, expected);
  EXPECT_EQ(r.run.unbuildableCells.size(), reported.size());  // each once
  // Everything else is built.
  EXPECT_EQ(r.run.placements.size() + reported.size(), shape.size());
  for (const DepositRecord& p : r.run.placements) EXPECT_EQ(reported.count(p.cell), 0u);
  EXPECT_EQ(r.run.robotsRescued, 0);
}

// The depots' doors held at the end, against the log: the doors (where robots pick up), and
// the cells where a robot stays for good.
TEST(StallSwarmTest, ARobotStalledForGoodOnADoorMovesTheDoorAndNoRobotLeavesByTheOldOne) {
  // Robots that die within a minute, never carried off, two depots on the wall's rim: some die
  // on a door. That depot opens a new door in a free rim cell; no robot picks up a cube at the
  // old one after the fault, and no door is held when the run ends. (With seed 4 the dead fill
  // the whole rim, and a door then stays held: the seeds here leave the rim free cells.)
  const ShapeMap shape = loadBuiltinShape(*findBuiltinShape("wall"));
  int moved = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    SwarmConfig c = failingSwarm(-1);
    c.depots = 2;
    const LoggedSwarm r = runWithLog(shape, c, seed);
    std::set<Cell> doors;   // cells where a robot has picked up a cube so far
    std::set<Cell> closed;  // doors a robot died on for good
    int pickupsAtClosedDoors = 0;
    for (const LoggedEvent& e : r.events) {
      const Message m = decodeMessage(e.channel, e.data);
      if (const auto* f = std::get_if<FaultEvent>(&m)) {
        if (f->kind == FaultKind::kRobotAbandoned && doors.count(f->cell) > 0) {
          closed.insert(f->cell);
        }
      } else if (const auto* s = std::get_if<RobotState>(&m)) {
        if (s->mode != RobotMode::kPickingUp) continue;
        doors.insert(s->position);
        pickupsAtClosedDoors += closed.count(s->position) > 0 ? 1 : 0;
      }
    }
    EXPECT_EQ(r.run.depots, 2);
    EXPECT_EQ(pickupsAtClosedDoors, 0) << "seed " << seed;
    EXPECT_EQ(r.run.depotDoorsHeld, 0) << "seed " << seed;
    EXPECT_EQ(static_cast<int>(closed.size()), r.run.depotDoorsMoved) << "seed " << seed;
    EXPECT_LE(doors.size(), 2u + static_cast<std::size_t>(r.run.depotDoorsMoved));
    expectLegal(shape, r.run);
    moved += r.run.depotDoorsMoved;
  }
  EXPECT_GT(moved, 0) << "no robot died on a door in any run: the test shows nothing";
}

TEST(StallSwarmTest, TheLogHasAStalledRobotStandInItsCellUntilItIsCarriedOff) {
  // The log once let a robot that stalled on the lattice walk on along its route: no route
  // end, no failed state. Where readers of the log (replay, render, export) put it matters.
  const ShapeMap shape = loadBuiltinShape(*findBuiltinShape("wall"));
  int checked = 0, carried = 0;
  for (uint64_t seed = 1; seed <= 3; ++seed) {
    const LoggedSwarm r = runWithLog(shape, failingSwarm(60), seed);
    RobotTraffic traffic;
    std::map<std::string, Cell> stalled;
    const auto modeOf = [&traffic](const std::string& robot, SimTime t) {
      for (const RobotState& s : traffic.at(t)) {
        if (s.robot == robot) return s.mode;
      }
      return RobotMode::kIdle;
    };
    for (const LoggedEvent& e : r.events) {
      const Message m = decodeMessage(e.channel, e.data);
      if (std::holds_alternative<RobotState>(m) || std::holds_alternative<RobotRoute>(m)) {
        traffic.take(m);
      }
      // Failed where it stalled, until it is gone (carried off, just before its recovery).
      for (const auto& [robot, cell] : stalled) {
        const RobotMode mode = modeOf(robot, e.timestamp);
        if (mode == RobotMode::kGone) continue;
        EXPECT_EQ(mode, RobotMode::kFailed) << robot << " at " << e.timestamp;
        EXPECT_EQ(traffic.position(robot, e.timestamp), cell) << robot << " at " << e.timestamp;
        ++checked;
      }
      const auto* f = std::get_if<FaultEvent>(&m);
      if (f == nullptr) continue;
      if (f->kind == FaultKind::kRobotStalled) {
        EXPECT_EQ(modeOf(f->source, f->utime), RobotMode::kFailed) << f->source;
        EXPECT_EQ(traffic.position(f->source, f->utime), f->cell) << f->source;
        stalled[f->source] = f->cell;
      } else if (f->kind == FaultKind::kRobotRecovered) {
        EXPECT_EQ(stalled.erase(f->source), 1u) << f->source;
        EXPECT_EQ(modeOf(f->source, f->utime), RobotMode::kGone) << f->source;
        ++carried;
      }
    }
    traffic.finish(r.events.back().timestamp);
    EXPECT_TRUE(traffic.problems().empty()) << traffic.problems().front();
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(carried, 0);
}

TEST(StallSwarmTest, SameSeedSameLogWithStallsAndRescues) {
  const ShapeMap shape = loadBuiltinShape(*findBuiltinShape("wall"));
  const LoggedSwarm a = runWithLog(shape, failingSwarm(60), 2);
  const LoggedSwarm b = runWithLog(shape, failingSwarm(60), 2);
  EXPECT_EQ(a.bytes, b.bytes);
  int faults = 0;
  for (const LoggedEvent& e : a.events) faults += e.channel == channels::kFault ? 1 : 0;
  EXPECT_GT(faults, 0);
}

}  // namespace
}  // namespace swarmbuild
