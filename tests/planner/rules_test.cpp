// The lattice rules on hand-made cases (the paper's Fig. 2 among them) and against the
// reference oracle on random shapes.
#include "planner/rules.hpp"

#include "maps/shape_io.hpp"
#include "planner/assembly_state.hpp"
#include "planner/plane_cut_check.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sequence_generator.hpp"
#include "tests/support/random_shapes.hpp"
#include "tests/support/reference_rules.hpp"

#include <gtest/gtest.h>

#include <set>
#include <vector>

namespace swarmbuild {
namespace {

// A grid holding `cells` as remaining cubes over their bounding box (or `box` if given).
struct Grid {
  explicit Grid(const std::vector<Cell>& cells) : map(cells, "test") {
    layout = GridLayout(map.bounds());
    states.assign(layout.size(), CellState::kEmpty);
    for (int32_t i = 0; i < layout.size(); ++i) {
      if (layout.cell(i).z < 0) states[i] = CellState::kGround;
    }
    for (const Cell& c : cells) states[layout.index(c)] = CellState::kRemaining;
  }
  int32_t at(Cell c) const { return layout.index(c); }
  ShapeMap map;
  GridLayout layout;
  std::vector<CellState> states;
};

TEST(RulesTest, CubeBetweenTwoOthersIsNotInsertable) {
  // Fig. 2(a): a column of three; the middle one has cubes above and below.
  const Grid dut({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}});
  EXPECT_FALSE(isInsertable(dut.layout, dut.states.data(), dut.at({0, 0, 1})));
  EXPECT_TRUE(isInsertable(dut.layout, dut.states.data(), dut.at({0, 0, 2})));
  EXPECT_EQ(occupiedFaces(dut.layout, dut.states.data(), dut.at({0, 0, 2})), 1);
}

TEST(RulesTest, CubeBetweenCubeAndGroundIsNotInsertable) {
  const Grid dut({{0, 0, 0}, {0, 0, 1}});
  EXPECT_FALSE(isInsertable(dut.layout, dut.states.data(), dut.at({0, 0, 0})));
  EXPECT_EQ(occupiedFaces(dut.layout, dut.states.data(), dut.at({0, 0, 0})), 2);
}

TEST(RulesTest, FourNeighboursNeverInsertable) {
  // Fig. 2(b): any four face neighbours include an opposite pair.
  const Grid dut({{1, 1, 0}, {0, 1, 1}, {2, 1, 1}, {1, 0, 1}, {1, 1, 1}});
  EXPECT_FALSE(isInsertable(dut.layout, dut.states.data(), dut.at({1, 1, 1})));
}

TEST(RulesTest, ThreeNeighboursOnDistinctAxesAreInsertable) {
  const Grid dut(
      {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}});
  // The top corner of a 2x2x2 block touches one cube along each axis: k = 3, insertable. A
  // bottom corner also has the ground under it: k = 4, not insertable.
  EXPECT_TRUE(isInsertable(dut.layout, dut.states.data(), dut.at({1, 1, 1})));
  EXPECT_EQ(occupiedFaces(dut.layout, dut.states.data(), dut.at({1, 1, 1})), 3);
  EXPECT_EQ(occupiedFaces(dut.layout, dut.states.data(), dut.at({1, 1, 0})), 4);
  EXPECT_FALSE(isInsertable(dut.layout, dut.states.data(), dut.at({1, 1, 0})));
}

TEST(RulesTest, BridgeBetweenLongProtrusionsDisconnects) {
  // Fig. 2(c): two long towers joined by one cube at the top; the cantilevered cube hanging on
  // the joint is cut off when the joint goes, and the joint itself is removable.
  std::vector<Cell> cells;
  for (int z = 0; z < 20; ++z) {
    cells.push_back({0, 0, z});
    cells.push_back({2, 0, z});
  }
  cells.push_back({1, 0, 19});  // joint
  cells.push_back({1, 0, 20});  // hangs on the joint only
  const Grid dut(cells);
  ConnectivityChecker checker(dut.layout);
  EXPECT_FALSE(checker.removalKeepsConnected(dut.states.data(), dut.at({1, 0, 19})));
  EXPECT_FALSE(removalIsLocallySafe(dut.layout, dut.states.data(), dut.at({1, 0, 19})));
  // A tower cube removed halfway cuts the top of its tower off... unless the joint holds it:
  // the top of tower 0 still hangs on the joint and tower 2.
  EXPECT_TRUE(checker.removalKeepsConnected(dut.states.data(), dut.at({0, 0, 10})));
  EXPECT_GT(checker.searchedCells(), 0u);  // needed the global search: local test cannot see it
}

TEST(RulesTest, LocalTestSeesShortLoops) {
  // A 2x2 wall: the top corner's two neighbours (below it and beside it) are joined through
  // the diagonal cube, inside its 3x3x3 neighbourhood.
  const Grid dut({{0, 0, 0}, {1, 0, 0}, {0, 0, 1}, {1, 0, 1}});
  EXPECT_TRUE(removalIsLocallySafe(dut.layout, dut.states.data(), dut.at({1, 0, 1})));
}

TEST(RulesTest, ReachabilitySeesEnclosedCavities) {
  // A closed 3x3x3 shell with an empty centre: the centre is not reachable.
  std::vector<Cell> cells;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        if (!(x == 1 && y == 1 && z == 1)) cells.push_back({x, y, z});
  const Grid dut(cells);
  std::vector<uint8_t> reachable;
  computeReachable(dut.layout, dut.states.data(), reachable);
  EXPECT_EQ(reachable[dut.at({1, 1, 1})], 0);
  EXPECT_FALSE(isReachableFromOutside(dut.layout, dut.states.data(), dut.at({1, 1, 1})));
  EXPECT_TRUE(isReachableFromOutside(dut.layout, dut.states.data(), dut.at({1, 1, 1}),
                                     /*remainingIsEmpty=*/true));

  // A cavity of two cells: a straight line of free cells from one crosses the other and ends
  // at a wall, not outside.
  std::vector<Cell> box;
  for (int x = 0; x < 4; ++x)
    for (int y = 0; y < 3; ++y)
      for (int z = 0; z < 3; ++z)
        if (!(y == 1 && z == 1 && (x == 1 || x == 2))) box.push_back({x, y, z});
  const Grid hollow(box);
  for (const Cell c : {Cell{1, 1, 1}, Cell{2, 1, 1}}) {
    EXPECT_FALSE(isReachableFromOutside(hollow.layout, hollow.states.data(), hollow.at(c)));
  }
}

// Every rule of the grid code agrees with the oracle, on every cube of random shapes.
TEST(RulesTest, AgreesWithReferenceOnRandomShapes) {
  Rng rng(20261213);
  int globalSearches = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const ShapeMap map = test_support::randomShape(rng, 5 + trial % 30, 3 + trial % 4, "random");
    const Grid dut(map.cells());
    const reference::CellSet present(map.cells().begin(), map.cells().end());
    ConnectivityChecker checker(dut.layout);
    std::vector<uint8_t> reach;
    computeReachable(dut.layout, dut.states.data(), reach);
    for (const Cell& c : map.cells()) {
      const int32_t i = dut.at(c);
      reference::CellSet rest = present;
      rest.erase(c);
      SCOPED_TRACE(::testing::Message() << "trial " << trial << " cube " << toString(c));
      EXPECT_EQ(isInsertable(dut.layout, dut.states.data(), i), reference::insertable(rest, c));
      EXPECT_EQ(occupiedFaces(dut.layout, dut.states.data(), i), reference::occupiedFaces(rest, c));
      const bool keeps = checker.removalKeepsConnected(dut.states.data(), i);
      EXPECT_EQ(keeps, reference::connected(rest));
      if (removalIsLocallySafe(dut.layout, dut.states.data(), i)) {
        EXPECT_TRUE(reference::connected(rest)) << "the local test must be sound";
      } else {
        ++globalSearches;
      }
      bool touchesReachable = false;
      for (int32_t d : dut.layout.faceStrides()) touchesReachable |= reach[i + d] != 0;
      EXPECT_EQ(touchesReachable, reference::reachable(rest, c, map.bounds()));
      // The single-cell search (its straight lines first, then the search) says the same.
      EXPECT_EQ(isReachableFromOutside(dut.layout, dut.states.data(), i),
                reference::reachable(rest, c, map.bounds()));
    }
  }
  EXPECT_GT(globalSearches, 50) << "the random shapes must exercise the global search";
}

// `parts` - 1 shapes on the way from `whole` to nothing: cubes drawn at random are taken away
// while insertable and disconnecting nothing, by the exact search alone (not the local tests
// under test, nor the sampler that uses them).
std::vector<ShapeMap> peeled(const ShapeMap& whole, int parts, uint64_t seed) {
  Grid grid(whole.cells());
  ConnectivityChecker exact(grid.layout);
  std::vector<Cell> left = whole.cells();
  std::vector<ShapeMap> out;
  Rng rng(seed);
  const std::size_t total = left.size();
  for (int part = parts - 1; part >= 1; --part) {
    const std::size_t keep =
        total * static_cast<std::size_t>(part) / static_cast<std::size_t>(parts);
    for (std::size_t misses = 0; left.size() > keep;) {
      const std::size_t k = rng.uniformBelow(left.size());
      const int32_t i = grid.at(left[k]);
      if (!isInsertable(grid.layout, grid.states.data(), i) ||
          !exact.removalKeepsConnected(grid.states.data(), i)) {
        if (++misses > 100 * left.size()) {
          ADD_FAILURE() << "no removable cube left in " << whole.source();
          return out;
        }
        continue;
      }
      misses = 0;
      grid.states[i] = CellState::kEmpty;
      left[k] = left.back();
      left.pop_back();
    }
    out.emplace_back(left, whole.source());
  }
  return out;
}

// Random shapes (cubes next to the grid's edges, loops, parts hanging on one cube), thin
// towers and tunnelled built-in shapes, whole and half built: what the local tests are checked
// on against the exact search.
std::vector<AssemblyState> tunnelledAndRandomStates() {
  Rng rng(11);
  std::vector<AssemblyState> states;
  for (int trial = 0; trial < 60; ++trial) {
    states.emplace_back(test_support::randomShape(rng, 10 + trial * 3, 3 + trial % 6, "random"));
  }
  // Thin towers: the box is clipped to the grid, and the ground layer lies inside it.
  states.emplace_back(ShapeMap({{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {0, 0, 3}}, "tower"));
  states.emplace_back(ShapeMap({{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {1, 0, 0}}, "arch of four"));
  states.emplace_back(loadShape("sponge:2"));
  // Sponges and towers part taken apart: full of open loops, broken tunnel walls and
  // overhangs, as the sampler sees them. Every fiftieth of the way for the sponge, whose
  // tunnels give the ring and plane tests their cases, every tenth for the tower.
  for (const auto& [name, parts] : {std::pair{"sponge:3", 50}, std::pair{"eiffel", 10}}) {
    for (ShapeMap& part : peeled(loadShape(name), parts, 5)) states.emplace_back(std::move(part));
  }
  states.emplace_back(loadShape("arch"));
  return states;
}

TEST(ConnectivityCheckerTest, ReportsThePartARemovalCutsOff) {
  // Over the sampler's cells, a removal that disconnects reports the part it cuts off: a set
  // of remaining cubes, none on the ground, closed (every occupied neighbour of one is in it
  // or is the removed cube), and the faces of the removed cube that touch it. Half-built
  // states too: their fixed cubes reach the ground through fixed cubes, so no part holds one.
  std::vector<AssemblyState> states = tunnelledAndRandomStates();
  Rng rng(3);
  for (int trial = 0; trial < 30; ++trial) {
    const ShapeMap shape = test_support::randomShape(rng, 20 + trial * 4, 3 + trial % 5, "random");
    const auto order = findCompletion(AssemblyState(shape), 7, 3);
    if (!order) continue;
    states.emplace_back(
        shape,
        std::vector<Cell>(order->begin(), order->begin() + static_cast<long>(order->size() / 2)));
  }
  int cuts = 0;
  int multiContact = 0;
  for (const AssemblyState& state : states) {
    const GridLayout& layout = state.layout();
    const StageSnapshot snapshot(state);
    const SampleCells cells{snapshot.cells().data(), state.states().data()};
    ConnectivityChecker dut(layout);
    for (const Cell& c : state.target().cells()) {
      const int32_t i = layout.index(c);
      if (state.states()[i] != CellState::kRemaining) continue;
      unsigned faces = 0;
      std::vector<int32_t> part;
      if (dut.removalKeepsConnected(cells, i, &faces, &part)) continue;
      SCOPED_TRACE(::testing::Message() << toString(c) << " in " << state.target().source());
      ++cuts;
      ASSERT_FALSE(part.empty());
      const std::set<int32_t> inPart(part.begin(), part.end());
      EXPECT_EQ(inPart.size(), part.size()) << "a cell listed twice";
      unsigned touching = 0;
      for (int d = 0; d < 6; ++d) {
        if (inPart.count(i + layout.faceStride(d)) != 0) touching |= 1u << d;
      }
      EXPECT_EQ(faces, touching) << "the faces that touch the part";
      multiContact += (faces & (faces - 1)) != 0 ? 1 : 0;
      for (int32_t p : part) {
        EXPECT_EQ(state.states()[p], CellState::kRemaining);
        for (int32_t d : layout.faceStrides()) {
          const int32_t n = p + d;
          if (n == i || !isOccupied(state.states()[n])) continue;
          EXPECT_TRUE(inPart.count(n) == 1) << "the part is open, or on the ground";
        }
      }
    }
  }
  EXPECT_GT(cuts, 200);
  EXPECT_GT(multiContact, 15);  // parts that touch it on two faces (34 when written)
}

TEST(PlaneCutCheck, AgreesWithTheExactSearch) {
  // The rings and the planes say "joined" only where the removal is safe, on every insertable
  // cube. Each must also settle cases the cheaper tests before it leave open, or it is dead
  // weight: the ring where a diagonal is missing, the plane where the ring is broken.
  int ringsOnly = 0, planesOnly = 0, neither = 0;
  for (const AssemblyState& state : tunnelledAndRandomStates()) {
    const GridLayout& layout = state.layout();
    const PlaneCutCheck dut(layout);
    ConnectivityChecker exact(layout);
    const std::vector<uint8_t>& cells = state.targetCells();
    for (const Cell& c : state.target().cells()) {
      const int32_t i = layout.index(c);
      if (!isInsertable(layout, state.states().data(), i)) continue;
      const bool safe = exact.removalKeepsConnected(state.states().data(), i);
      const bool rings = dut.ringsJoin(cells.data(), i);
      const bool planes = dut.planesJoin(cells.data(), i);
      SCOPED_TRACE(::testing::Message() << toString(c) << " in " << state.target().source());
      EXPECT_TRUE(safe || !rings) << "the ring test must be sound";
      EXPECT_TRUE(safe || !planes) << "the plane test must be sound";
      EXPECT_TRUE(planes || !rings) << "the plane's window holds every ring";
      const bool diagonals = removalIsLocallySafe(layout, state.states().data(), i);
      ringsOnly += rings && !diagonals;
      planesOnly += planes && !rings;
      neither += safe && !planes;
    }
  }
  // 664, 29 and 53 when written.
  EXPECT_GT(ringsOnly, 300);
  EXPECT_GT(planesOnly, 12);
  EXPECT_GT(neither, 20) << "some safe removals need the search";
}

TEST(PlaneCutCheck, GoesAroundTunnels) {
  // A wall in the x-z plane standing on the ground, w + 2 wide and tall, with a square tunnel
  // through it along y, w wide, just below and beside its top-left corner cube c. The
  // neighbours of c (to its right and below it) are joined only the long way round the tunnel,
  // which reaches w + 1 cells away from c along each axis: inside the ring for w = 1, inside
  // the plane's window (6 cells) up to w = 5.
  for (const int w : {1, 2, 3, 5, 6}) {
    const int top = w + 1;
    std::vector<Cell> cells;
    for (int x = 0; x <= w + 1; ++x) {
      for (int z = 0; z <= top; ++z) {
        const bool tunnel = x >= 1 && x <= w && z >= top - w && z <= top - 1;
        if (!tunnel) cells.push_back({x, 0, z});
      }
    }
    const AssemblyState state(ShapeMap(cells, "wall"));
    const int32_t c = state.layout().index({0, 0, top});
    ConnectivityChecker exact(state.layout());
    SCOPED_TRACE(::testing::Message() << "tunnel " << w << " wide");
    ASSERT_TRUE(isInsertable(state.layout(), state.states().data(), c));
    ASSERT_TRUE(exact.removalKeepsConnected(state.states().data(), c));
    const PlaneCutCheck dut(state.layout());
    EXPECT_EQ(dut.ringsJoin(state.targetCells().data(), c), w == 1);
    EXPECT_EQ(dut.planesJoin(state.targetCells().data(), c), w <= 5);
  }
}

}  // namespace
}  // namespace swarmbuild
