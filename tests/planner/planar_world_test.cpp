// The planar world (DESIGN.md section 1b): one layer under a lid, cells reached through the
// plane alone. The grid rules agree with the reference rules' planar variant; Algorithm 1's
// first placements follow the exact distribution of disassembly orders in the plane (chi-square
// at fixed seeds, with a check that the test can fail); every sampled planar sequence is legal
// by the reference rules.
#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "planner/assembly_state.hpp"
#include "planner/lattice_world.hpp"
#include "planner/rules.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sequence_generator.hpp"
#include "planner/site_safety.hpp"
#include "tests/support/chi_square.hpp"
#include "tests/support/random_shapes.hpp"
#include "tests/support/reference_rules.hpp"
#include "tests/support/reference_sampler.hpp"
#include "tests/support/sampler_homogeneity.hpp"

#include <gtest/gtest.h>

#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace swarmbuild {
namespace {

constexpr LatticeWorld kPlanar = LatticeWorld::kPlanar;
const AttachmentRates kUnit{"unit", {1, 1, 1}};

ShapeMap builtin(std::string_view name) { return loadBuiltinShape(*findBuiltinShape(name)); }

// A closed square frame of outer side `side` in the plane, with the post cells `post` inside.
ShapeMap frameWithPost(int side, const std::vector<Cell>& post, const std::string& name) {
  std::vector<Cell> cells;
  for (int x = 0; x < side; ++x) {
    for (int y = 0; y < side; ++y) {
      if (x == 0 || y == 0 || x == side - 1 || y == side - 1) cells.push_back({x, y, 0});
    }
  }
  cells.insert(cells.end(), post.begin(), post.end());
  return ShapeMap(cells, name);
}

std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

TEST(PlanarWorldTest, TheWorldsParseAndShowAndTheFlagRefusesOthers) {
  EXPECT_EQ(parseLatticeWorld("3d"), LatticeWorld::k3d);
  EXPECT_EQ(parseLatticeWorld("planar"), kPlanar);
  EXPECT_EQ(toString(kPlanar), "planar");
  EXPECT_EQ(toString(LatticeWorld::k3d), "3d");
  EXPECT_EQ(toString(LatticeWorld::k3dOpen), "3d-open");
  EXPECT_EQ(parseLatticeWorld("3d-open"), LatticeWorld::k3dOpen);
  EXPECT_EQ(errorOf([] { parseLatticeWorld("flat"); }),
            "--world \"flat\": unknown world; expected 3d, planar or 3d-open");
}

TEST(PlanarWorldTest, ATargetWithACubeAboveThePlaneIsRefusedNamingTheMapAndTheCube) {
  const ShapeMap wall = builtin("wall");
  EXPECT_EQ(errorOf([&] { AssemblyState dut(wall, kPlanar); }),
            "wall: the cube at (0,0,1) is above z = 0: the planar world (--world planar) has "
            "one layer");
  EXPECT_NO_THROW(AssemblyState(wall, LatticeWorld::k3d));
  // A retarget keeps the world, and so is refused the same way.
  AssemblyState planar(ShapeMap({{0, 0, 0}}, "dot"), kPlanar);
  EXPECT_EQ(errorOf([&] {
              planar.setTarget(ShapeMap({{0, 0, 0}, {0, 0, 1}}, "stack"));
            }),
            "stack: the cube at (0,0,1) is above z = 0: the planar world (--world planar) has "
            "one layer");
  EXPECT_EQ(planar.world(), kPlanar);
}

TEST(PlanarWorldTest, AFrameMustGetItsPostBeforeItCloses) {
  // The frame of 4 x 4 with a post at (1,1): with the whole frame built, the post can only be
  // reached from above, which the planar world's lid forbids.
  const ShapeMap target = frameWithPost(4, {{1, 1, 0}}, "frame");
  std::vector<Cell> frame;
  for (const Cell& c : target.cells()) {
    if (c != Cell{1, 1, 0}) frame.push_back(c);
  }
  const AssemblyState planar(target, frame, kPlanar);
  const AssemblyState spatial(target, frame, LatticeWorld::k3d);
  EXPECT_EQ(planar.checkPlacement({1, 1, 0}), PlacementVerdict::kUnreachable);
  EXPECT_EQ(spatial.checkPlacement({1, 1, 0}), PlacementVerdict::kLegal);
  const reference::CellSet built(frame.begin(), frame.end());
  EXPECT_FALSE(reference::legalPlacement(built, target, {1, 1, 0}, kPlanar));
  EXPECT_TRUE(reference::legalPlacement(built, target, {1, 1, 0}));
  // The sampler of the finished frame's stage finds no sequence in the plane: a dead state.
  const StageSnapshot snapshot(planar);
  SequenceGenerator dut(snapshot);
  Rng rng(1);
  EXPECT_EQ(dut.sample(rng, kUnit).status, PlanStatus::kStuck);
  EXPECT_FALSE(findCompletion(planar, 1, 4).has_value());
  EXPECT_TRUE(findCompletion(spatial, 1, 4).has_value());
}

TEST(PlanarWorldTest, TheConfigurationIsTheSubstrateAndTheInPlaneNeighbours) {
  // Fig. 8(b)'s three outlets: open floor (k = 1), against one wall (2), in a corner (3).
  const ShapeMap target({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {5, 5, 0}}, "square");
  const AssemblyState dut(target, {{1, 0, 0}, {0, 1, 0}}, kPlanar);
  EXPECT_EQ(dut.configuration({5, 5, 0}), 1);
  EXPECT_EQ(dut.configuration({1, 1, 0}), 3);
  const AssemblyState wall(target, {{1, 0, 0}}, kPlanar);
  EXPECT_EQ(wall.configuration({1, 1, 0}), 2);
  EXPECT_EQ(wall.configuration({0, 0, 0}), 2);
}

TEST(PlanarWorldTest, GridRulesAgreeWithTheReferenceRulesOnRandomPlanarStates) {
  // Every cell of random planar targets, with random subsets built (any set of cubes of the
  // plane stands on the substrate, so every subset is a state, dead ones included): the same
  // verdict (legal or not) and the same configuration from the grid rules and the oracle; and
  // every empty cell of the plane reachable exactly when the oracle finds a path in the plane.
  Rng rng(1801);
  int legal = 0, unreachable = 0, checked = 0;
  for (int trial = 0; trial < 80; ++trial) {
    // Random shapes, and frames with random posts whose frame is mostly built and posts
    // sparsely, to shut free cells in within the plane.
    const bool frame = trial % 2 == 1;
    const int side = 4 + trial % 5;
    std::vector<Cell> post;
    for (int x = 1; x < side - 1; ++x) {
      for (int y = 1; y < side - 1; ++y) {
        if (rng.uniformBelow(3) == 0) post.push_back({x, y, 0});
      }
    }
    const ShapeMap target =
        frame ? frameWithPost(side, post, "frame")
              : test_support::randomPlanarShape(rng, 10 + trial % 30, 4 + trial % 6, "random");
    const auto onRing = [&](Cell c) {
      return frame && (c.x == 0 || c.y == 0 || c.x == side - 1 || c.y == side - 1);
    };
    std::vector<Cell> subset;
    const uint64_t third = frame ? 1 : 1 + rng.uniformBelow(3);  // a third, two, all but none
    for (const Cell& c : target.cells()) {
      const bool ringCube = onRing(c) && rng.uniformBelow(8) != 0;
      if (ringCube || rng.uniformBelow(3) < third) subset.push_back(c);
    }
    const AssemblyState state(target, subset, kPlanar);
    const reference::CellSet built(subset.begin(), subset.end());
    for (const Cell& c : target.cells()) {
      if (built.count(c)) continue;
      const bool expected = reference::legalPlacement(built, target, c, kPlanar);
      const PlacementVerdict verdict = state.checkPlacement(c);
      EXPECT_EQ(verdict == PlacementVerdict::kLegal, expected) << "trial " << trial;
      EXPECT_EQ(state.configuration(c), reference::occupiedFaces(built, c));
      legal += expected ? 1 : 0;
      unreachable += verdict == PlacementVerdict::kUnreachable ? 1 : 0;
      ++checked;
    }
    // The disassembly view: every target cell present but the removed ones.
    const GridLayout& layout = state.layout();
    std::vector<CellState> states = state.states();
    reference::CellSet present(target.cells().begin(), target.cells().end());
    for (const Cell& c : target.cells()) {
      if (rng.uniformBelow(3) != 0) continue;
      present.erase(c);
      states[static_cast<std::size_t>(layout.index(c))] = CellState::kEmpty;
    }
    std::vector<uint8_t> reachable;
    computeReachable(layout, states.data(), reachable, kPlanar);
    for (int32_t i = 0; i < layout.size(); ++i) {
      const Cell c = layout.cell(i);
      if (c.z != 0 || !layout.inBox(c) ||
          states[static_cast<std::size_t>(i)] != CellState::kEmpty) {
        if (c.z != 0) {
          EXPECT_EQ(reachable[static_cast<std::size_t>(i)], 0) << "off the plane";
        }
        continue;
      }
      EXPECT_EQ(reachable[static_cast<std::size_t>(i)] != 0,
                reference::reachable(present, c, target.bounds(), kPlanar))
          << "trial " << trial << " cell " << toString(c);
    }
  }
  // The states must offer both verdicts, and cells shut in within the plane.
  EXPECT_GT(legal, 200);
  EXPECT_GT(unreachable, 30);
  EXPECT_GT(checked, 300);
}

// Small planar cases whose disassembly orders can be enumerated (11 to 13 cubes left).
struct PlanarCase {
  std::string name;
  ShapeMap target;
  std::vector<Cell> built;
};

std::vector<PlanarCase> planarCases() {
  std::vector<PlanarCase> cases;
  // A frame with a post inside: the post is removable only once the frame has a gap, and
  // assembled only before it closes. In 3-D it could come at any time.
  cases.push_back({"frame_post", frameWithPost(4, {{1, 1, 0}}, "frame_post"), {}});
  // A larger frame with a post of two, half the frame built.
  cases.push_back({"frame_post_partial",
                   frameWithPost(5, {{2, 2, 0}, {2, 1, 0}}, "frame_post_partial"),
                   {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}, {0, 1, 0}, {4, 1, 0}}});
  // A comb of three teeth one cell apart, the slots closed by a bar: a frame with two holes.
  std::vector<Cell> comb;
  for (int x = 0; x < 5; ++x) comb.push_back({x, 0, 0});
  for (int x = 0; x < 5; x += 2) comb.push_back({x, 1, 0});
  for (int x = 0; x < 5; ++x) comb.push_back({x, 2, 0});
  cases.push_back({"closed_comb", ShapeMap(comb, "closed_comb"), {}});
  // Random planar shapes, partly built along a sampled sequence, 11 cubes left.
  Rng rng(8128);
  for (const char* name : {"random_a", "random_b", "random_c"}) {
    const ShapeMap shape = test_support::randomPlanarShape(rng, 22, 6, name);
    const AssemblyState empty(shape, kPlanar);
    const StageSnapshot snapshot(empty);
    SequenceGenerator generator(snapshot);
    const SequenceSample s = generator.sample(rng, kUnit, /*recordOrder=*/true);
    cases.push_back({name, shape, std::vector<Cell>(s.order.begin(), s.order.end() - 11)});
  }
  return cases;
}

// First placements of `samples` runs of Algorithm 1 from `state`; stuck runs counted apart.
std::map<Cell, int> sampleFirstPlacements(const AssemblyState& state, uint64_t seed, int samples,
                                          int* stuck) {
  const StageSnapshot snapshot(state);
  SequenceGenerator dut(snapshot);
  Rng rng(seed);
  std::map<Cell, int> observed;
  for (int i = 0; i < samples; ++i) {
    const SequenceSample s = dut.sample(rng, kUnit);
    if (s.status == PlanStatus::kOk) {
      ++observed[s.first];
    } else {
      ++*stuck;
    }
  }
  return observed;
}

TEST(PlanarWorldTest, FirstPlacementFollowsTheExactDistributionInThePlane) {
  constexpr int kSamples = 20000;
  for (const PlanarCase& c : planarCases()) {
    SCOPED_TRACE(c.name);
    const reference::CellSet fixed(c.built.begin(), c.built.end());
    ASSERT_LE(c.target.size() - fixed.size(), 13u);
    double stuck = 0;
    const auto exact = reference::exactFirstPlacement(
        c.target, fixed, [](Cell) { return 1.0; }, &stuck, kPlanar);
    ASSERT_GE(exact.size(), 2u) << "a case must offer a choice";
    int stuckRuns = 0;
    const std::map<Cell, int> observed = sampleFirstPlacements(
        AssemblyState(c.target, c.built, kPlanar), deriveSeed(2718, c.name), kSamples, &stuckRuns);
    EXPECT_EQ(stuck, 0.0);
    EXPECT_EQ(stuckRuns, 0);
    const double p = support::chiSquarePValue(observed, exact, kSamples - stuckRuns);
    EXPECT_GT(p, 1e-3) << "sampled first placements differ from the exact planar distribution";
  }
}

TEST(PlanarWorldTest, TheChiSquareTestTellsThePlanarWorldFromTheSpatialOne) {
  // The test can fail: on the frame with a post, the post comes first in a quarter of the 3-D
  // orders and less often in the plane (the frame must stay open). The planar sampler's counts
  // are rejected against the 3-D exact distribution, and the 3-D sampler's against the planar
  // one, while each passes against its own.
  constexpr int kSamples = 20000;
  const PlanarCase c = planarCases()[0];
  const auto planarExact = reference::exactFirstPlacement(
      c.target, {}, [](Cell) { return 1.0; }, nullptr, kPlanar);
  const auto spatialExact = reference::exactFirstPlacement(c.target, {}, [](Cell) { return 1.0; });
  ASSERT_NE(planarExact, spatialExact);
  int stuck = 0;
  const auto planar = sampleFirstPlacements(AssemblyState(c.target, kPlanar), 31, kSamples, &stuck);
  const auto spatial =
      sampleFirstPlacements(AssemblyState(c.target, LatticeWorld::k3d), 32, kSamples, &stuck);
  ASSERT_EQ(stuck, 0);
  EXPECT_GT(support::chiSquarePValue(planar, planarExact, kSamples), 1e-3);
  EXPECT_GT(support::chiSquarePValue(spatial, spatialExact, kSamples), 1e-3);
  EXPECT_LT(support::chiSquarePValue(planar, spatialExact, kSamples), 1e-6);
  EXPECT_LT(support::chiSquarePValue(spatial, planarExact, kSamples), 1e-6);
}

TEST(PlanarWorldTest, MatchesTheReferenceSamplerOnMediumPlanarShapes) {
  // Too big to enumerate: the fast sampler against the from-scratch reference sampler in the
  // plane (two-sample chi-square test of homogeneity), on the built-in frame with its post and
  // on random shapes a third built.
  constexpr int kSamples = 1200;
  Rng shapes(5150);
  std::vector<std::pair<ShapeMap, std::vector<Cell>>> cases;
  cases.emplace_back(builtin("frame_post"), std::vector<Cell>{});
  for (int trial = 0; trial < 2; ++trial) {
    const ShapeMap target = test_support::randomPlanarShape(shapes, 40, 9, "medium");
    const AssemblyState empty(target, kPlanar);
    const StageSnapshot start(empty);
    SequenceGenerator g0(start);
    const SequenceSample seq = g0.sample(shapes, kUnit, /*recordOrder=*/true);
    ASSERT_EQ(seq.status, PlanStatus::kOk);
    cases.emplace_back(target,
                       std::vector<Cell>(seq.order.begin(),
                                         seq.order.begin() + static_cast<long>(target.size() / 3)));
  }
  for (std::size_t trial = 0; trial < cases.size(); ++trial) {
    SCOPED_TRACE(trial);
    const auto& [target, built] = cases[trial];
    const AssemblyState state(target, built, kPlanar);
    support::expectFastSamplerMatchesReference(state, kSamples, deriveSeed(7, trial),
                                               deriveSeed(8, trial));
  }
}

TEST(PlanarWorldTest, EverySampledPlanarSequenceIsLegalByTheReferenceRules) {
  // The planar built-ins and random planar shapes, from nothing and from partial states
  // reached legally: every sequence replays legally in the plane and completes the target.
  Rng rng(4711);
  std::vector<ShapeMap> shapes = {builtin("disk"), builtin("frame_post"), builtin("comb")};
  for (int trial = 0; trial < 40; ++trial) {
    shapes.push_back(test_support::randomPlanarShape(rng, 8 + trial % 40, 4 + trial % 8, "random"));
  }
  int checked = 0;
  for (std::size_t trial = 0; trial < shapes.size(); ++trial) {
    const ShapeMap& target = shapes[trial];
    const AssemblyState empty(target, kPlanar);
    const StageSnapshot first(empty);
    SequenceGenerator g0(first);
    const SequenceSample full = g0.sample(rng, kUnit, /*recordOrder=*/true);
    ASSERT_EQ(full.status, PlanStatus::kOk) << target.source() << " " << trial;
    ASSERT_EQ(reference::illegalInOrder(target, {}, full.order, kPlanar), 0)
        << target.source() << " " << trial;
    const std::size_t prefix = rng.uniformBelow(full.order.size());
    const std::vector<Cell> built(full.order.begin(),
                                  full.order.begin() + static_cast<long>(prefix));
    const AssemblyState state(target, built, kPlanar);
    const StageSnapshot snapshot(state);
    SequenceGenerator dut(snapshot);
    for (int s = 0; s < 5; ++s) {
      const SequenceSample sample = dut.sample(rng, kUnit, /*recordOrder=*/true);
      ASSERT_EQ(sample.status, PlanStatus::kOk) << target.source() << " " << trial;
      EXPECT_EQ(sample.steps, static_cast<int32_t>(target.size() - prefix));
      EXPECT_EQ(sample.order.front(), sample.first);
      EXPECT_EQ(reference::illegalInOrder(target, built, sample.order, kPlanar), 0)
          << target.source() << " " << trial;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 5 * static_cast<int>(shapes.size()));
}

TEST(PlanarWorldTest, JointSiteSafetyKeepsThePostReachableInThePlane) {
  // The frame built but for a corner and the gap next to it, the post not yet: the only
  // completion is the post, the gap, the corner. The post and the gap are each a site, but the
  // gap filled would shut the post in. In 3-D both may be promoted together.
  const ShapeMap target = frameWithPost(4, {{1, 1, 0}}, "frame");
  std::vector<Cell> built;
  for (const Cell& c : target.cells()) {
    if (c != Cell{1, 1, 0} && c != Cell{1, 0, 0} && c != Cell{0, 0, 0}) built.push_back(c);
  }
  const AssemblyState planar(target, built, kPlanar);
  JointSiteSet dut(planar, {});
  EXPECT_EQ(dut.tryAdd({1, 1, 0}), std::nullopt);
  EXPECT_EQ(dut.tryAdd({1, 0, 0}), std::optional<std::string>("would shut a site in"));
  const AssemblyState spatial(target, built, LatticeWorld::k3d);
  JointSiteSet both(spatial, {});
  EXPECT_EQ(both.tryAdd({1, 1, 0}), std::nullopt);
  EXPECT_EQ(both.tryAdd({1, 0, 0}), std::nullopt);
  // The planner promotes only sets safe in the plane: the gap never with the post unbuilt.
  PlannerConfig config;
  config.threads = 1;
  const SamplingPlanner planner(config, AttachmentRates::experimental());
  const StagePlan plan = planner.plan(planar, 5);
  ASSERT_EQ(plan.status, PlanStatus::kOk);
  for (const Candidate& site : plan.sites) EXPECT_NE(site.cell, (Cell{1, 0, 0}));
}

}  // namespace
}  // namespace swarmbuild
