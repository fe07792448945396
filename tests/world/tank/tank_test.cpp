// The physical tank: captures only at open sinks, modules bump off cubes and walls, the feed
// keeps M free, and a seed gives the same tank bit for bit.
#include "world/tank/tank.hpp"

#include "maps/error.hpp"
#include "world/tank/attraction_trials.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <vector>

namespace {

using swarmbuild::Cell;
using swarmbuild::fromSeconds;
using swarmbuild::tank::CaptureEvent;
using swarmbuild::tank::ModuleState;
using swarmbuild::tank::Tank;
using swarmbuild::tank::TankConfig;
using swarmbuild::tank::Vec2;
using swarmbuild::tank::WorkArea;

const WorkArea kArea{{0, 0, 0}, {2, 2, 0}};

// Distance from p to the unit square of cell c, cm (0 inside).
double distanceToCell(const Vec2& p, const Cell& c) {
  const double dx = std::max({c.x - p.x(), 0.0, p.x() - (c.x + 1)});
  const double dy = std::max({c.y - p.y(), 0.0, p.y() - (c.y + 1)});
  return std::hypot(dx, dy);
}

TEST(TankTest, ModulesBumpOffCubesAndWallsAndAClosedSinkNeverCaptures) {
  TankConfig config;
  config.modules = 8;
  config.margin = 2;
  config.agitation = 120;  // hard shaking, so that modules hit the structure often
  Tank dut(config, kArea, 7);
  // A 2 x 2 block with a gap: (2, 0) is a cell whose sink opens and closes again.
  for (const Cell& c : {Cell{0, 0, 0}, Cell{1, 0, 0}, Cell{0, 1, 0}, Cell{1, 1, 0}}) dut.addCube(c);
  dut.scatterModules();
  dut.openSink(Cell{2, 0, 0});
  dut.closeSink(Cell{2, 0, 0});
  EXPECT_FALSE(dut.sinkOpen(Cell{2, 0, 0}));
  double closest = 1e9;
  for (int s = 0; s < 60 * 60; ++s) {  // one simulated minute
    ASSERT_TRUE(dut.step().empty()) << "a capture with no open sink at step " << s;
    for (const ModuleState& m : dut.modules()) {
      for (const Cell& c : dut.cubes()) {
        // The module's inscribed disc (radius 0.5 cm) never enters a cube.
        ASSERT_GE(distanceToCell(m.position, c), 0.45) << "module " << m.id << " in a cube";
        closest = std::min(closest, distanceToCell(m.position, c));
      }
      ASSERT_GT(m.position.x(), dut.bounds().xMin + 0.45);
      ASSERT_LT(m.position.x(), dut.bounds().xMax - 0.45);
      ASSERT_GT(m.position.y(), dut.bounds().yMin + 0.45);
      ASSERT_LT(m.position.y(), dut.bounds().yMax - 0.45);
    }
  }
  EXPECT_LT(closest, 0.6) << "no module ever touched the structure: the test saw no bump";
  EXPECT_EQ(dut.modules().size(), 8u);
  EXPECT_EQ(dut.cubes().size(), 4u);
}

TEST(TankTest, OnlyTheOpenSinkCapturesAndTheFeedKeepsMFree) {
  TankConfig config;
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    Tank dut(config, kArea, seed);
    dut.addCube(Cell{1, 1, 0});
    dut.scatterModules();
    // (0, 1) beside the cube is open; (2, 1) on the other side was open and is closed again.
    dut.openSink(Cell{2, 1, 0});
    dut.openSink(Cell{0, 1, 0});
    dut.closeSink(Cell{2, 1, 0});
    ASSERT_EQ(dut.openSinks(), (std::vector<Cell>{Cell{0, 1, 0}}));
    const Vec2 nearSink(-0.6, 1.5);
    EXPECT_GT(dut.flow().velocity(nearSink).x(), 1.0);  // drawn towards the sink
    const std::vector<CaptureEvent> captures = dut.advanceUntil(fromSeconds(300), true);
    ASSERT_EQ(captures.size(), 1u) << "seed " << seed;
    EXPECT_EQ(captures[0].cell, (Cell{0, 1, 0}));
    EXPECT_GT(captures[0].t, 0);
    EXPECT_LE(captures[0].t, dut.now());
    // The captured module is a cube now, its sink closed, and a new module entered.
    EXPECT_FALSE(dut.sinkOpen(Cell{0, 1, 0}));
    EXPECT_EQ(dut.cubes().size(), 2u);
    EXPECT_EQ(dut.flow().velocity(nearSink), Vec2::Zero());  // solved again: no sink left
    const std::vector<ModuleState> free = dut.modules();
    ASSERT_EQ(free.size(), 4u);
    EXPECT_EQ(free.back().id, 4);
    EXPECT_LT((free.back().position - dut.inlet()).norm(), 1.0);
    for (const ModuleState& m : free) EXPECT_NE(m.id, captures[0].module);
    // With no sink left open, nothing more is captured.
    EXPECT_TRUE(dut.advanceUntil(dut.now() + fromSeconds(30), false).empty());
  }
}

TEST(TankTest, ASinkNeedsAnEmptyCellInsideTheTank) {
  Tank dut(TankConfig{}, kArea, 1);
  dut.addCube(Cell{1, 1, 0});
  EXPECT_THROW(
      {
        try {
          dut.openSink(Cell{1, 1, 0});
        } catch (const swarmbuild::Error& e) {
          EXPECT_STREQ(e.what(), "sink at (1, 1, 0): the cell holds a cube");
          throw;
        }
      },
      swarmbuild::Error);
  EXPECT_THROW(dut.openSink(Cell{40, 0, 0}), swarmbuild::Error);
}

TEST(TankTest, SameSeedSameTankBitForBit) {
  const auto run = [](uint64_t seed) {
    Tank dut(TankConfig{}, kArea, seed);
    dut.addCube(Cell{1, 0, 0});
    dut.scatterModules();
    dut.advanceUntil(fromSeconds(2), false);
    dut.openSink(Cell{0, 0, 0});
    std::vector<CaptureEvent> captures = dut.advanceUntil(fromSeconds(20), false);
    std::vector<double> state;
    for (const CaptureEvent& c : captures) state.push_back(static_cast<double>(c.t));
    for (const ModuleState& m : dut.modules()) {
      state.insert(state.end(), {m.position.x(), m.position.y(), m.angle, m.velocity.x()});
    }
    return state;
  };
  EXPECT_EQ(run(3), run(3));
  EXPECT_NE(run(3), run(4));
}

TEST(TankTest, TheFixedStructuresHaveTheirConfiguration) {
  // k = 1 + the sink cell's occupied in-plane neighbours (DESIGN.md section 1b).
  for (int k = 1; k <= 3; ++k) {
    int neighbours = 0;
    for (const Cell& c : swarmbuild::tank::fixedStructure(k)) {
      if (std::abs(c.x) + std::abs(c.y) == 1) ++neighbours;
      EXPECT_NE(c, (Cell{0, 0, 0}));
    }
    EXPECT_EQ(1 + neighbours, k);
  }
}

}  // namespace
