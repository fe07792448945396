// The planner node over memq://: every kind of bad report is handled, counted and shown in the
// status; changes and censuses; a restart from the log (or a census) resumes exactly; and a
// node with one reporter in lock step makes the same run as OnlineAssembly.
#include "world/bus/planner_node.hpp"
#include "tests/support/scratch_dir.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "world/arrival_model.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/gillespie_reporter.hpp"
#include "world/bus/log_replay.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/message_codec.hpp"
#include "world/bus/planner_service.hpp"
#include "world/online_assembly.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <memory>
#include <set>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;

ShapeMap row(int length) {
  std::vector<Cell> cells;
  for (int x = 0; x < length; ++x) cells.push_back({x, 0, 0});
  return ShapeMap(cells, "row");
}

ShapeMap column(int height) {
  std::vector<Cell> cells;
  for (int z = 0; z < height; ++z) cells.push_back({0, 0, z});
  return ShapeMap(cells, "column");
}

ShapeMap builtin(std::string_view name) { return loadBuiltinShape(*findBuiltinShape(name)); }

PlannerConfig testConfig() {
  PlannerConfig c;
  c.threads = 1;
  return c;
}

PlacementReport report(const std::string& who, int64_t seq, Cell cell, double seconds,
                       int64_t epoch = -1) {
  return {fromSeconds(seconds), who, seq, cell, epoch};
}

// A planner node on its own memq bus, with the test listening to what it publishes.
class Harness {
 public:
  explicit Harness(const ShapeMap& target, const std::vector<Cell>& built = {},
                   const std::string& logPath = "", uint64_t seed = 7)
      : bus_("memq://") {
    // Subscribe before anything is published: memq drops messages nobody listens to.
    bus_.subscribe(channels::kSites, [this](const Delivery& d) {
      sites.push_back(std::get<SiteSet>(*d.message));
      published.push_back(channels::kSites);
    });
    bus_.subscribe(channels::kPlacementAck, [this](const Delivery& d) {
      acks.push_back(std::get<PlacementAck>(*d.message));
      published.push_back(channels::kPlacementAck);
    });
    bus_.subscribe(channels::kStatus, [this](const Delivery& d) {
      statuses.push_back(std::get<PlannerStatus>(*d.message));
    });
    bus_.subscribe(channels::kTarget, [this](const Delivery& d) {
      // The test's own requests come back too: keep the node's announcements.
      if (d.message == nullptr) return;
      const auto& t = std::get<TargetChange>(*d.message);
      if (t.kind == TargetKind::kInForce) targets.push_back(t);
    });
    if (!logPath.empty()) log_ = std::make_unique<EventLogWriter>(logPath);
    node = std::make_unique<PlannerNode>(
        "dut", AssemblyState(target, built),
        SamplingPlanner(testConfig(), AttachmentRates::experimental()), seed);
    service_ = std::make_unique<PlannerService>(*node, bus_, log_.get());
    service_->announceStart("");
    settle();
  }

  void send(const Message& m) {
    bus_.publish(m);
    settle();
  }
  void sendRaw(std::string_view channel, const std::vector<uint8_t>& bytes) {
    bus_.publishRaw(channel, bytes);
    settle();
  }
  void settle() {
    bus_.drain();
    service_->update();
    bus_.drain();
  }
  void finish() { service_->finish("test over"); }
  const PlannerStatus& status() const { return statuses.back(); }
  const ReportCounters& counters() const { return statuses.back().reports; }
  MessageBus& bus() { return bus_; }

  std::unique_ptr<PlannerNode> node;
  std::vector<SiteSet> sites;
  std::vector<PlannerStatus> statuses;
  std::vector<TargetChange> targets;
  std::vector<PlacementAck> acks;
  std::vector<std::string_view> published;  // the channels of site sets and acks, in order

 private:
  MessageBus bus_;
  std::unique_ptr<EventLogWriter> log_;
  std::unique_ptr<PlannerService> service_;
};

class PlannerNodeTest : public ::testing::Test {
 protected:
  swarmbuild::support::ScratchDir scratch_{"node"};
  fs::path dir_ = scratch_.path();
  std::string path(const std::string& name) const { return (dir_ / name).string(); }
};

TEST_F(PlannerNodeTest, StartsByAnnouncingItselfAndPublishingEpochZero) {
  Harness dut(builtin("wall"));
  ASSERT_GE(dut.statuses.size(), 2u);
  EXPECT_EQ(dut.statuses.front().state, NodeState::kStarting);
  EXPECT_EQ(dut.statuses.front().planner.samples, 40);
  EXPECT_EQ(dut.statuses.front().seed, 7u);
  ASSERT_EQ(dut.targets.size(), 1u);
  EXPECT_EQ(dut.targets[0].kind, TargetKind::kInForce);
  EXPECT_EQ(dut.targets[0].cells.size(), 32u);
  ASSERT_EQ(dut.sites.size(), 1u);
  EXPECT_EQ(dut.sites[0].epoch, 0);
  EXPECT_EQ(dut.sites[0].seed, stageSeed(7, 0));
  EXPECT_EQ(dut.sites[0].status, PlanStatus::kOk);
  // Joint site safety may promote fewer than N = 4 on a thin wall (ends of a row conflict).
  EXPECT_GE(dut.sites[0].sites.size(), 1u);
  EXPECT_LE(dut.sites[0].sites.size(), 4u);
  EXPECT_EQ(dut.status().state, NodeState::kRunning);
  EXPECT_EQ(dut.status().epoch, 0);
}

TEST_F(PlannerNodeTest, DuplicateReportsAreCountedAndIgnored) {
  Harness dut(row(4));
  dut.send(report("r", 1, {0, 0, 0}, 1));
  dut.send(report("r", 1, {0, 0, 0}, 1));  // the same report again
  dut.send(report("r", 1, {3, 0, 0}, 2));  // a different cell, but a seq already used
  EXPECT_EQ(dut.counters().received, 3);
  EXPECT_EQ(dut.counters().applied, 1);
  EXPECT_EQ(dut.counters().duplicate, 2);
  EXPECT_EQ(dut.status().assembled, 1);
  EXPECT_NE(dut.status().detail.find("report r#1 at (3,0,0): a duplicate; ignored"),
            std::string::npos)
      << dut.status().detail;
}

TEST_F(PlannerNodeTest, EachReportOnTheBusGetsExactlyOneAckBeforeTheNextPlan) {
  Harness dut(row(4), {}, path("acks.lcm"));
  EXPECT_TRUE(dut.acks.empty());  // the start records are not acked
  dut.published.clear();
  dut.send(report("module-1", 1, {0, 0, 0}, 1));
  ASSERT_EQ(dut.acks.size(), 1u);
  EXPECT_EQ(dut.acks[0],
            (PlacementAck{fromSeconds(1), "module-1", 1, {0, 0, 0}, ReportOutcome::kApplied}));
  EXPECT_EQ(dut.acks[0].utime, dut.node->now());
  // The ack goes out as the report is handled, before the plan it caused.
  EXPECT_EQ(dut.published,
            (std::vector<std::string_view>{channels::kPlacementAck, channels::kSites}));
  dut.finish();
  // Acks are not logged: the log holds the report and the planner's outputs only.
  for (const LoggedEvent& e : readEventLog(path("acks.lcm")).events) {
    EXPECT_NE(e.channel, channels::kPlacementAck) << "event " << e.eventNumber;
  }
  ReplayOptions check;
  check.check = true;
  const LogReplay replayed = replayLogFile(path("acks.lcm"), check);
  EXPECT_TRUE(replayed.mismatches.empty());
  EXPECT_EQ(replayed.node->counters().received, 1);
  EXPECT_EQ(replayed.node->counters().applied, 1);
}

TEST_F(PlannerNodeTest, ADuplicateReportIsAckedAsADuplicate) {
  Harness dut(row(4));
  dut.send(report("module-1", 1, {0, 0, 0}, 1));
  dut.send(report("module-1", 1, {0, 0, 0}, 1));  // resent: the first ack was lost, say
  ASSERT_EQ(dut.acks.size(), 2u);
  EXPECT_EQ(dut.acks[0].outcome, ReportOutcome::kApplied);
  EXPECT_EQ(dut.acks[1],
            (PlacementAck{fromSeconds(1), "module-1", 1, {0, 0, 0}, ReportOutcome::kDuplicate}));
  EXPECT_EQ(dut.counters().duplicate, 1);
}

TEST_F(PlannerNodeTest, EveryHandledReportIsAckedWithItsOutcome) {
  Harness dut(row(3));
  dut.send(report("r", 1, {9, 9, 0}, 1));  // outside the target
  dut.send(report("", 1, {0, 0, 0}, 2));   // no reporter name
  dut.send(report("r", 2, {0, 0, 0}, 3));
  dut.send(report("s", 1, {0, 0, 0}, 4));        // the cell is full
  dut.sendRaw(channels::kPlacement, {1, 2, 3});  // undecodable: nobody to ack
  dut.send(TargetChange{fromSeconds(5), TargetKind::kRequest, -1, "x", {{0, 0, 0}}});
  std::vector<ReportOutcome> outcomes;
  for (const PlacementAck& a : dut.acks) outcomes.push_back(a.outcome);
  EXPECT_EQ(outcomes,
            (std::vector<ReportOutcome>{ReportOutcome::kNotInTarget, ReportOutcome::kMalformed,
                                        ReportOutcome::kApplied, ReportOutcome::kAlreadyFull}));
  ASSERT_EQ(dut.acks.size(), 4u);
  EXPECT_EQ(dut.acks[0].cell, (Cell{9, 9, 0}));
  EXPECT_EQ(dut.acks[0].reporter, "r");
  EXPECT_EQ(dut.acks[1].reporter, "");
  EXPECT_EQ(dut.acks[3].reporter, "s");
  EXPECT_EQ(dut.acks[3].seq, 1);

  Harness column3(column(3));
  column3.send(report("r", 3, {0, 0, 2}, 3));  // touches nothing known yet
  ASSERT_EQ(column3.acks.size(), 1u);
  EXPECT_EQ(column3.acks[0].outcome, ReportOutcome::kHeld);
}

TEST_F(PlannerNodeTest, LostAndReorderedReportsAreCountedAndStillApplied) {
  Harness dut(row(5));
  dut.send(report("r", 1, {0, 0, 0}, 1));
  dut.send(report("r", 4, {4, 0, 0}, 4));  // 2 and 3 are missing so far
  EXPECT_EQ(dut.counters().missing, 2);
  dut.send(report("r", 2, {1, 0, 0}, 2));  // overtaken by 4: reordered, fills a gap
  EXPECT_EQ(dut.counters().reordered, 1);
  EXPECT_EQ(dut.counters().missing, 1);
  EXPECT_EQ(dut.counters().applied, 3);
  EXPECT_EQ(dut.counters().late, 1);  // placed at 2 s, after the report placed at 4 s
  EXPECT_EQ(dut.status().assembled, 3);
  // Another reporter's numbers are its own.
  dut.send(report("other", 1, {2, 0, 0}, 5));
  EXPECT_EQ(dut.counters().missing, 1);
  EXPECT_EQ(dut.counters().duplicate, 0);
}

TEST_F(PlannerNodeTest, LateReportsAreCountedAndApplied) {
  Harness dut(row(3));
  dut.send(report("a", 1, {0, 0, 0}, 10));
  dut.send(report("b", 1, {2, 0, 0}, 5));  // placed before a's cube, reported after it
  EXPECT_EQ(dut.counters().late, 1);
  EXPECT_EQ(dut.counters().applied, 2);
  EXPECT_EQ(dut.node->now(), fromSeconds(10));  // the clock never runs backwards
  const AssemblyRun history = dut.node->history();
  ASSERT_EQ(history.placements.size(), 2u);
  EXPECT_EQ(history.placements[1].t, fromSeconds(5));  // recorded when it happened
}

TEST_F(PlannerNodeTest, ReportsOutsideTheTargetAreRecordedNotPlanned) {
  Harness dut(row(3));
  dut.send(report("r", 1, {9, 9, 0}, 1));
  EXPECT_EQ(dut.counters().notInTarget, 1);
  EXPECT_EQ(dut.status().offTarget, 1);
  EXPECT_EQ(dut.status().assembled, 0);
  EXPECT_NE(dut.status().detail.find("not a cell of the target"), std::string::npos);
  dut.send(report("s", 1, {9, 9, 0}, 2));  // the same cell again: it is full
  EXPECT_EQ(dut.counters().notInTarget, 1);
  EXPECT_EQ(dut.counters().alreadyFull, 1);
  EXPECT_EQ(dut.node->offTargetCells(), (std::vector<Cell>{{9, 9, 0}}));
}

TEST_F(PlannerNodeTest, ReportsForFullCellsAreIgnored) {
  Harness dut(row(3));
  dut.send(report("a", 1, {0, 0, 0}, 1));
  dut.send(report("b", 1, {0, 0, 0}, 2));
  EXPECT_EQ(dut.counters().alreadyFull, 1);
  EXPECT_EQ(dut.counters().applied, 1);
  EXPECT_EQ(dut.status().assembled, 1);
}

TEST_F(PlannerNodeTest, AConflictIsRecordedAppliedAndPlanningCarriesOn) {
  Harness dut(row(5));
  dut.send(report("r", 1, {0, 0, 0}, 1));
  dut.send(report("r", 2, {1, 0, 0}, 2));
  dut.send(report("r", 3, {3, 0, 0}, 3));
  // Legal, but fatal: (2,0,0) lies between two cubes now. The node says so.
  EXPECT_EQ(dut.counters().conflict, 0);
  EXPECT_EQ(dut.status().state, NodeState::kDead);
  EXPECT_EQ(dut.sites.back().status, PlanStatus::kStuck);
  EXPECT_TRUE(dut.sites.back().sites.empty());
  EXPECT_NE(dut.status().detail.find("dead state"), std::string::npos);
  // A robot pushes a cube in anyway: the rules forbid it, but it is there.
  dut.send(report("r", 4, {2, 0, 0}, 4));
  EXPECT_EQ(dut.counters().conflict, 1);
  EXPECT_EQ(dut.counters().applied, 4);
  EXPECT_EQ(dut.status().assembled, 4);
  EXPECT_EQ(dut.status().state, NodeState::kRunning);  // (4,0,0) can still be built
  ASSERT_EQ(dut.sites.back().status, PlanStatus::kOk);
  EXPECT_EQ(dut.sites.back().sites.front().cell, (Cell{4, 0, 0}));
  ASSERT_EQ(dut.node->conflicts().size(), 1u);
  EXPECT_EQ(dut.node->conflicts()[0].cell, (Cell{2, 0, 0}));
  dut.send(report("r", 5, {4, 0, 0}, 5));
  EXPECT_EQ(dut.status().state, NodeState::kComplete);
  EXPECT_EQ(dut.sites.back().status, PlanStatus::kComplete);
}

TEST_F(PlannerNodeTest, AReportTouchingNothingIsHeldUntilItsSupportIsKnown) {
  Harness dut(column(3));
  dut.send(report("r", 3, {0, 0, 2}, 3));  // overtook the reports of the cubes below it
  EXPECT_EQ(dut.counters().unsupported, 1);
  EXPECT_EQ(dut.status().held, 1);
  EXPECT_EQ(dut.status().assembled, 0);
  dut.send(report("r", 1, {0, 0, 0}, 1));
  EXPECT_EQ(dut.status().held, 1);
  dut.send(report("r", 2, {0, 0, 1}, 2));
  EXPECT_EQ(dut.status().held, 0);
  EXPECT_EQ(dut.status().assembled, 3);
  EXPECT_EQ(dut.counters().applied, 3);
  EXPECT_EQ(dut.status().state, NodeState::kComplete);
}

TEST_F(PlannerNodeTest, MalformedAndUndecodableMessagesAreCounted) {
  Harness dut(row(3));
  dut.send(report("", 1, {0, 0, 0}, 1));
  dut.send(report("r", 0, {0, 0, 0}, 1));
  dut.send(PlacementReport{-5, "r", 1, {0, 0, 0}, -1});
  EXPECT_EQ(dut.counters().malformed, 3);
  EXPECT_EQ(dut.status().assembled, 0);
  dut.sendRaw(channels::kPlacement, {1, 2, 3});
  dut.sendRaw(channels::kTarget, std::vector<uint8_t>(64, 0xFF));
  const std::vector<uint8_t> wrongType = {0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 0};
  dut.sendRaw(channels::kCensus, wrongType);
  EXPECT_EQ(dut.counters().undecodable, 3);
  EXPECT_NE(dut.status().detail.find("undecodable message on SWARMBUILD_CENSUS"), std::string::npos)
      << dut.status().detail;
  // Still planning normally.
  dut.send(report("r", 1, {0, 0, 0}, 1));
  EXPECT_EQ(dut.status().assembled, 1);
}

TEST_F(PlannerNodeTest, PlacementsOffThePromotedSitesAreCounted) {
  Harness dut(builtin("wall"));
  const SiteSet first = dut.sites.back();
  dut.send(report("r", 1, first.sites[0].cell, 1, first.epoch));
  EXPECT_EQ(dut.counters().offSite, 0);
  // A legal cell that the last site set did not promote.
  Cell other{};
  for (const Cell& c : dut.node->state().target().cells()) {
    bool promoted = false;
    for (const Candidate& s : dut.sites.back().sites) promoted |= s.cell == c;
    if (!promoted && dut.node->state().checkPlacement(c) == PlacementVerdict::kLegal) {
      other = c;
      break;
    }
  }
  dut.send(report("r", 2, other, 2, dut.sites.back().epoch));
  EXPECT_EQ(dut.counters().offSite, 1);
  EXPECT_EQ(dut.counters().applied, 2);
}

TEST_F(PlannerNodeTest, TargetChangesAndRateUpdatesFromTheBus) {
  Harness dut(row(3));
  dut.send(report("r", 1, {0, 0, 0}, 1));
  dut.send(TargetChange{fromSeconds(2), TargetKind::kRequest, -1, "longer", row(6).cells()});
  EXPECT_EQ(dut.status().targetVersion, 1);
  EXPECT_EQ(dut.status().targetCubes, 6);
  EXPECT_EQ(dut.status().changesAccepted, 1);
  ASSERT_EQ(dut.targets.size(), 2u);  // the start, and the new target in force
  EXPECT_EQ(dut.targets.back().version, 1);
  EXPECT_EQ(dut.sites.back().targetVersion, 1);
  // One that drops a built cube is refused, with the reason.
  dut.send(TargetChange{fromSeconds(3), TargetKind::kRequest, -1, "elsewhere", {{5, 5, 0}}});
  EXPECT_EQ(dut.status().changesRefused, 1);
  EXPECT_EQ(dut.status().targetVersion, 1);
  EXPECT_NE(dut.status().detail.find("refused"), std::string::npos);
  // Repeated cells are refused too, not a crash.
  dut.send(TargetChange{fromSeconds(3), TargetKind::kRequest, -1, "twice", {{0, 0, 0}, {0, 0, 0}}});
  EXPECT_EQ(dut.status().changesRefused, 2);
  // Announcements of a target in force (by anyone) are not requests.
  dut.send(TargetChange{fromSeconds(3), TargetKind::kInForce, 9, "theirs", {{7, 7, 0}}});
  EXPECT_EQ(dut.status().changesRefused, 2);
  EXPECT_EQ(dut.status().targetVersion, 1);

  dut.send(RateUpdate{fromSeconds(4), {"slow", {100, 100, 100}}});
  EXPECT_EQ(dut.node->planner().rates().name, "slow");
  EXPECT_EQ(dut.status().changesAccepted, 2);
  EXPECT_GT(dut.sites.back().estimate.expected, 100);
  dut.send(RateUpdate{fromSeconds(5), {"bad", {1, -1, 1}}});
  EXPECT_EQ(dut.node->planner().rates().name, "slow");
  EXPECT_EQ(dut.status().changesRefused, 3);
  EXPECT_NE(dut.status().detail.find("E2 = -1: expected a positive number of seconds"),
            std::string::npos)
      << dut.status().detail;
}

TEST_F(PlannerNodeTest, ACensusAddsTheCubesTheNodeDidNotKnow) {
  Harness dut(column(4));
  dut.send(report("r", 1, {0, 0, 0}, 1));
  // Lost reports: the survey finds (0,0,1) and (0,0,2); (5,5,5) is outside the target.
  dut.send(Census{fromSeconds(5), "survey", {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {5, 5, 5}}});
  EXPECT_EQ(dut.status().assembled, 3);
  EXPECT_EQ(dut.counters().censusCubes, 2);
  EXPECT_EQ(dut.counters().notInTarget, 1);
  EXPECT_EQ(dut.status().remaining, 1);
  EXPECT_EQ(dut.sites.back().sites.front().cell, (Cell{0, 0, 3}));
}

TEST_F(PlannerNodeTest, ARestartFromTheLogResumesExactly) {
  const ShapeMap wall = builtin("wall");
  const std::string logPath = path("a.lcm");
  Harness a(wall, {}, logPath);
  // A run with a bit of everything: good reports, a duplicate, a held cube, junk, a change.
  for (int i = 0; i < 6; ++i) {
    const SiteSet& s = a.sites.back();
    a.send(report("r", i + 1, s.sites[0].cell, i + 1.0, s.epoch));
  }
  a.send(report("r", 3, {0, 0, 0}, 3));
  a.send(report("q", 1, {7, 0, 3}, 7));  // nothing under it yet: held
  a.sendRaw(channels::kPlacement, {9, 9, 9});
  a.send(RateUpdate{fromSeconds(8), {"case1", {100, 1, 1}}});
  a.finish();
  const PlannerStatus before = a.node->status();

  const LogReplay restored = replayLogFile(logPath);
  PlannerNode& b = *restored.node;
  const PlannerStatus after = b.status();
  EXPECT_EQ(after.reports, before.reports);
  EXPECT_EQ(after.epoch, before.epoch);
  EXPECT_EQ(after.held, 1);
  EXPECT_EQ(after.changesAccepted, before.changesAccepted);
  EXPECT_EQ(b.state().assembled(), a.node->state().assembled());
  EXPECT_EQ(b.nextEpoch(), a.node->nextEpoch());
  EXPECT_EQ(b.planner().rates().name, "case1");
  EXPECT_EQ(b.now(), a.node->now());
  EXPECT_FALSE(b.needsPlan());

  // Both take the same next report and publish the same site set.
  const PlacementReport next =
      report("r", 7, a.sites.back().sites[0].cell, 9, a.sites.back().epoch);
  a.node->onPlacement(next);
  b.onPlacement(next);
  const SiteSet sa = a.node->plan();
  const SiteSet sb = b.plan();
  EXPECT_EQ(encodeMessage(sa), encodeMessage(sb));
  // An old report sent again after the restart is still a duplicate.
  EXPECT_EQ(b.onPlacement(report("r", 2, {0, 0, 0}, 2)), ReportOutcome::kDuplicate);

  // And the log replays with every site set and status reproduced.
  ReplayOptions check;
  check.check = true;
  const LogReplay checked = replayLogFile(logPath, check);
  EXPECT_TRUE(checked.mismatches.empty()) << checked.mismatches.front();
  EXPECT_EQ(checked.checkedSiteSets, a.node->nextEpoch() - 1);
  EXPECT_GT(checked.checkedStatuses, 5);
}

TEST_F(PlannerNodeTest, ARestartFromACensusKeepsTheStructure) {
  const ShapeMap wall = builtin("wall");
  Harness a(wall);
  for (int i = 0; i < 5; ++i) {
    a.send(report("r", i + 1, a.sites.back().sites[0].cell, i + 1.0, a.sites.back().epoch));
  }
  Harness b(wall);
  b.send(Census{a.node->now(), "survey", a.node->state().assembled()});
  EXPECT_EQ(b.status().assembled, 5);
  EXPECT_EQ(b.counters().censusCubes, 5);
  std::vector<Cell> builtA = a.node->state().assembled(), builtB = b.node->state().assembled();
  std::sort(builtA.begin(), builtA.end());
  std::sort(builtB.begin(), builtB.end());
  EXPECT_EQ(builtA, builtB);
  EXPECT_EQ(b.sites.back().status, PlanStatus::kOk);
}

TEST_F(PlannerNodeTest, WithOneReporterInLockStepItMakesTheSameRunAsAssemble) {
  const ShapeMap wall = builtin("wall");
  constexpr uint64_t kSeed = 4;
  GillespieArrivals arrivals;
  OnlineAssembly reference(AssemblyState(wall),
                           SamplingPlanner(testConfig(), AttachmentRates::experimental()),
                           AttachmentRates::experimental(), arrivals, kSeed);
  const AssemblyRun expected = reference.run();

  MessageBus bus("memq://");
  ReporterService reporter(GillespieReporter("arrivals", AttachmentRates::experimental(), kSeed),
                           bus);
  PlannerNode node("dut", AssemblyState(wall),
                   SamplingPlanner(testConfig(), AttachmentRates::experimental()), kSeed);
  PlannerService service(node, bus, nullptr);
  service.announceStart("");
  service.update();
  for (int round = 0; round < 1000 && !reporter.finished(); ++round) {
    bus.drain();
    reporter.update();
    bus.drain();
    service.update();
  }
  ASSERT_TRUE(reporter.finished());
  EXPECT_EQ(reporter.finalStatus(), PlanStatus::kComplete);
  const AssemblyRun got = node.history();
  ASSERT_EQ(got.placements.size(), expected.placements.size());
  for (std::size_t i = 0; i < got.placements.size(); ++i) {
    EXPECT_EQ(got.placements[i].cell, expected.placements[i].cell) << i;
    EXPECT_EQ(got.placements[i].t, expected.placements[i].t) << i;
    EXPECT_EQ(got.placements[i].stage, expected.placements[i].stage) << i;
  }
  ASSERT_EQ(got.stages.size(), expected.stages.size());
  EXPECT_EQ(got.stages.back().estimate.expected, expected.stages.back().estimate.expected);
  EXPECT_EQ(node.counters().applied, 32);
  EXPECT_EQ(node.counters().offSite, 0);
  EXPECT_EQ(reporter.resent(), 0);
}

TEST(GillespieReporterTest, DrawsExactlyAsGillespieArrivals) {
  const ShapeMap target({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}, {5, 0, 0}},
                        "sites");
  const AssemblyState state(target, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  SiteSet sites;
  sites.utime = fromSeconds(3);
  for (const Cell& c : std::vector<Cell>{{5, 0, 0}, {2, 0, 0}, {1, 1, 0}}) {
    Candidate candidate;
    candidate.cell = c;
    candidate.configuration = state.configuration(c);
    candidate.count = 1;
    sites.sites.push_back(candidate);
  }
  const AttachmentRates rates{"t", {4, 2, 1}};
  GillespieReporter dut("r", rates, 99);
  GillespieArrivals reference;
  Rng rng(deriveSeed(99, "arrivals"));
  for (int64_t epoch = 0; epoch < 200; ++epoch) {
    sites.epoch = epoch;
    const Arrival a = reference.next(sites.sites, state, rates, rng);
    const std::optional<PlacementReport> r = dut.respond(sites);
    ASSERT_TRUE(r);
    EXPECT_EQ(r->cell, sites.sites[a.site].cell);
    EXPECT_EQ(r->utime, sites.utime + fromSeconds(a.delay));
    EXPECT_EQ(r->seq, epoch + 1);
    EXPECT_EQ(r->siteEpoch, epoch);
  }
  EXPECT_FALSE(dut.respond(sites));  // already answered
}

// A reporter whose cache lags 2 site sets behind: on each newer set it acts on the one 2 sets
// older (the oldest it holds at first), on the next newer one when it has reported every site of
// that, and on the newest once the planner republishes it and has acknowledged its last report.
TEST(ReporterServiceTest, ALaggingReporterActsOnTheSiteSetItsCacheHolds) {
  MessageBus bus("memq://");
  std::vector<PlacementReport> reports;
  bus.subscribe(channels::kPlacement, [&reports](const Delivery& d) {
    reports.push_back(std::get<PlacementReport>(*d.message));
  });
  ReporterService dut(GillespieReporter("r", AttachmentRates::experimental(), 5), bus, 2);
  // Set e promotes cells (e, 0, 0), (e, 1, 0), ...: one site in set 0, three in the others.
  const auto siteSet = [](int64_t epoch, PlanStatus status = PlanStatus::kOk) {
    SiteSet s;
    s.epoch = epoch;
    s.utime = fromSeconds(10.0 * static_cast<double>(epoch));
    s.status = status;
    for (int j = 0; j < (epoch == 0 ? 1 : 3) && status == PlanStatus::kOk; ++j) {
      Candidate c;
      c.cell = {static_cast<int>(epoch), j, 0};
      c.configuration = 1;
      c.count = 1;
      s.sites.push_back(c);
    }
    return s;
  };
  const auto deliver = [&](const Message& m) {
    bus.publish(m);
    bus.drain();
    dut.update();
    bus.drain();
  };
  for (int64_t epoch = 0; epoch <= 5; ++epoch) deliver(siteSet(epoch));
  // Set 0 has one site: once it is reported, set 1 is the oldest with one left (sets 1 to 3),
  // then the cache reaches sets 2 and 3 (epochs 4 - 2 and 5 - 2).
  ASSERT_EQ(reports.size(), 6u);
  const std::vector<int64_t> epochs = {0, 1, 1, 1, 2, 3};
  std::set<Cell> cells;
  for (std::size_t i = 0; i < reports.size(); ++i) {
    SCOPED_TRACE(i);
    EXPECT_EQ(reports[i].siteEpoch, epochs[i]);
    EXPECT_EQ(reports[i].cell.x, epochs[i]);  // a site of the set it names
    EXPECT_EQ(reports[i].seq, static_cast<int64_t>(i) + 1);
    EXPECT_GE(reports[i].utime, fromSeconds(10.0 * static_cast<double>(i)));  // acts now
    EXPECT_TRUE(cells.insert(reports[i].cell).second) << "a cell it reported already";
  }
  EXPECT_EQ(dut.staleReports(), 4);  // all but the first two acted on an older set
  EXPECT_EQ(dut.reports(), 6);

  // Set 5 again, the last report not acknowledged: the same report again.
  deliver(siteSet(5));
  ASSERT_EQ(reports.size(), 7u);
  EXPECT_EQ(reports.back(), reports[5]);
  EXPECT_EQ(dut.resent(), 1);
  // Acknowledged, then set 5 again: the planner is quiet, the cache has caught up.
  deliver(PlacementAck{0, "r", 6, reports[5].cell, ReportOutcome::kAlreadyFull});
  deliver(siteSet(5));
  ASSERT_EQ(reports.size(), 8u);
  EXPECT_EQ(reports.back().siteEpoch, 5);
  EXPECT_EQ(reports.back().seq, 7);
  EXPECT_FALSE(dut.finished());
  deliver(siteSet(6, PlanStatus::kStuck));
  EXPECT_TRUE(dut.finished());
  EXPECT_EQ(dut.finalStatus(), PlanStatus::kStuck);
  EXPECT_EQ(reports.size(), 8u);
}

}  // namespace
}  // namespace swarmbuild
