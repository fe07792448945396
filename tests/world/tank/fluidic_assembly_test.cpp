// The fluidic transport model: the planner's sites as sinks in the tank. Captures happen only
// at open sinks, each is legal by the reference rules, a small planar shape completes, and the
// same seed gives the same placements and the same message bytes.
#include "world/tank/fluidic_assembly.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/reference_rules.hpp"
#include "world/bus/message_codec.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace swarmbuild::tank {
namespace {

// A 4 x 3 block with a notch: small enough to build in a few simulated seconds.
ShapeMap smallShape() {
  std::vector<Cell> cells;
  for (int x = 0; x < 4; ++x) {
    for (int y = 0; y < 3; ++y) {
      if (!(x == 3 && y == 2)) cells.push_back({x, y, 0});
    }
  }
  return ShapeMap(cells, "notched_block");
}

struct Recorded {
  FluidicRun run;
  std::vector<std::pair<SimTime, std::vector<uint8_t>>> messages;
  std::vector<Message> decoded;
};

Recorded assemble(const ShapeMap& target, uint64_t seed, FluidicConfig config = {}) {
  Recorded out;
  const AttachmentRates rates = AttachmentRates::experimental();
  out.run = runFluidicAssembly(AssemblyState(target, LatticeWorld::kPlanar),
                               SamplingPlanner(PlannerConfig{}, rates), config, seed,
                               [&out](SimTime t, const Message& m) {
                                 out.messages.emplace_back(t, encodeMessage(m));
                                 out.decoded.push_back(m);
                               });
  return out;
}

TEST(FluidicAssemblyTest, ASmallPlanarShapeCompletesWithEveryCaptureLegalAtAnOpenSink) {
  const ShapeMap target = smallShape();
  const Recorded r = assemble(target, 1);
  const FluidicRun& dut = r.run;
  EXPECT_TRUE(dut.complete);
  EXPECT_EQ(dut.stopReason, StopReason::kComplete);
  ASSERT_EQ(dut.placements.size(), target.size());
  EXPECT_EQ(dut.captures.size(), target.size());
  EXPECT_EQ(dut.illegalCaptures, 0);
  EXPECT_EQ(dut.capturesOffSite, 0);
  EXPECT_EQ(dut.invalidPlacements, 0);
  EXPECT_EQ(dut.deadStates, 0);
  EXPECT_GT(dut.physicsSteps, 0);
  // The oracle: every capture legal in the plane, in the order it happened.
  EXPECT_EQ(reference::illegalPlacements(target, dut.placements, LatticeWorld::kPlanar), 0);

  // From the log alone: each reported cell was a site of the set it names, the set in force.
  std::map<int64_t, std::vector<Cell>> sites;
  int64_t latest = -1;
  int reports = 0;
  for (const Message& m : r.decoded) {
    if (const auto* s = std::get_if<SiteSet>(&m)) {
      for (const Candidate& c : s->sites) sites[s->epoch].push_back(c.cell);
      latest = s->epoch;
    } else if (const auto* p = std::get_if<PlacementReport>(&m)) {
      ++reports;
      EXPECT_EQ(p->siteEpoch, latest);
      const std::vector<Cell>& open = sites[p->siteEpoch];
      EXPECT_NE(std::find(open.begin(), open.end(), p->cell), open.end())
          << "a capture at a closed cell " << toString(p->cell);
    }
  }
  EXPECT_EQ(reports, static_cast<int>(target.size()));
  // The first message says the world is planar (replay needs it).
  ASSERT_FALSE(r.decoded.empty());
  ASSERT_TRUE(std::holds_alternative<WorldRecord>(r.decoded.front()));
  EXPECT_EQ(std::get<WorldRecord>(r.decoded.front()).world, LatticeWorld::kPlanar);

  // In-situ attraction: one event per capture, exposure where sinks were open.
  int events = 0;
  for (const InSituAttraction& a : dut.attraction) {
    events += a.events;
    EXPECT_GE(a.exposure, 0);
    if (a.events > 0) {
      EXPECT_GT(a.exposure, 0);
    }
  }
  EXPECT_EQ(events, static_cast<int>(target.size()));
}

TEST(FluidicAssemblyTest, TheSameSeedGivesTheSamePlacementsAndMessageBytes) {
  const ShapeMap target = smallShape();
  const Recorded a = assemble(target, 7), b = assemble(target, 7), c = assemble(target, 8);
  ASSERT_EQ(a.run.placements.size(), b.run.placements.size());
  for (std::size_t i = 0; i < a.run.placements.size(); ++i) {
    EXPECT_EQ(a.run.placements[i].cell, b.run.placements[i].cell) << i;
    EXPECT_EQ(a.run.placements[i].t, b.run.placements[i].t) << i;
  }
  EXPECT_EQ(a.messages, b.messages);
  EXPECT_EQ(a.run.physicsSteps, b.run.physicsSteps);
  // Another seed, another run (the capture times differ).
  EXPECT_NE(a.messages, c.messages);
}

TEST(FluidicAssemblyTest, StopsAtTheTimeLimitWithoutACapture) {
  FluidicConfig config;
  config.maxSeconds = 0.05;  // a dozen Box2D steps: too short for any module to arrive
  const Recorded r = assemble(smallShape(), 1, config);
  EXPECT_FALSE(r.run.complete);
  EXPECT_EQ(r.run.stopReason, StopReason::kTimeLimit);
  EXPECT_TRUE(r.run.placements.empty());
  EXPECT_GE(r.run.totalTime, fromSeconds(config.maxSeconds));  // the run lasted to the limit
  EXPECT_GT(r.run.attraction[0].exposure, 0);
}

TEST(FluidicAssemblyTest, RefusesTheThreeDWorldAndBadConfigs) {
  const AttachmentRates rates = AttachmentRates::experimental();
  try {
    runFluidicAssembly(AssemblyState(smallShape()), SamplingPlanner(PlannerConfig{}, rates), {}, 1);
    FAIL() << "a 3-D state was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("planar world only"), std::string::npos) << e.what();
  }
  FluidicConfig bad;
  bad.tank.modules = 0;
  try {
    runFluidicAssembly(AssemblyState(smallShape(), LatticeWorld::kPlanar),
                       SamplingPlanner(PlannerConfig{}, rates), bad, 1);
    FAIL() << "--modules 0 was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("--modules 0"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace swarmbuild::tank
