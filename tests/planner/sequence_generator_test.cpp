// Algorithm 1: every sequence is a legal assembly order, and each step's draw is uniform among
// the removable cubes (exact enumeration + chi-square at fixed seeds).
#include "planner/sequence_generator.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/shape_io.hpp"
#include "planner/sampling_planner.hpp"
#include "tests/support/chi_square.hpp"
#include "tests/support/random_shapes.hpp"
#include "tests/support/reference_rules.hpp"
#include "tests/support/reference_sampler.hpp"
#include "tests/support/sampler_homogeneity.hpp"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <utility>
#include <vector>

namespace swarmbuild {
namespace {

const AttachmentRates kUnit{"unit", {1, 1, 1}};

using reference::illegalInOrder;  // the oracle's replay of a sampled sequence

TEST(SequenceGeneratorTest, ARefusedCubeIsFreeOnceTheCubesOfItsPartNextToItAreGone) {
  // What the sampler's refusals rest on (DisassemblySampler::AccessibleCube), checked with the
  // reference rules along random disassemblies: when removing y would cut off a part A, y
  // stays unremovable while one of A's cubes next to it (its contacts) is left, and once those
  // are gone, so is all of A. So y's own face mask tells when to test it again.
  Rng rng(2024);
  struct Refusal {
    Cell cube;
    reference::CellSet part;
    std::vector<Cell> contacts;
  };
  int freed = 0;
  int freedMulti = 0;  // with two contacts or more: where "A is gone" is not just "k is gone"
  int checks = 0;
  std::vector<ShapeMap> shapes;
  for (int trial = 0; trial < 60; ++trial) {
    shapes.push_back(test_support::randomShape(rng, 20 + trial % 40, 3 + trial % 5, "random"));
  }
  // Tables: a slab on one leg at its corner, and random cubes around. The leg's top touches
  // the slab on two faces, so the part it holds has two contacts.
  for (int trial = 0; trial < 30; ++trial) {
    const int side = 2 + trial % 3;
    const int height = 1 + trial % 4;
    std::vector<Cell> cells;
    for (int z = 0; z < height; ++z) cells.push_back({0, 0, z});
    for (int x = 0; x < side; ++x) {
      for (int y = 0; y < side; ++y) {
        if (x + y > 0) cells.push_back({x, y, height - 1});
      }
    }
    const ShapeMap extra = test_support::randomShape(rng, trial % 12, 4, "extra");
    for (const Cell& c : extra.cells()) {
      const Cell moved = c + Cell{side + 1, 0, 0};
      cells.push_back(moved);
    }
    shapes.emplace_back(cells, "table");
  }
  for (std::size_t trial = 0; trial < shapes.size(); ++trial) {
    const ShapeMap& shape = shapes[trial];
    reference::CellSet present(shape.cells().begin(), shape.cells().end());
    std::vector<Refusal> refusals;
    while (!present.empty()) {
      // Every refusal still open: y cuts off a cube while a contact is left; A is gone when
      // none is.
      for (auto it = refusals.begin(); it != refusals.end();) {
        const bool touching = std::any_of(it->contacts.begin(), it->contacts.end(),
                                          [&](Cell k) { return present.count(k) > 0; });
        reference::CellSet rest = present;
        rest.erase(it->cube);
        if (touching) {
          ASSERT_FALSE(reference::connected(rest)) << "trial " << trial;
          ++checks;
          ++it;
        } else {
          for (const Cell& a : it->part) ASSERT_EQ(present.count(a), 0u) << "trial " << trial;
          ++freed;
          freedMulti += it->contacts.size() > 1 ? 1 : 0;
          it = refusals.erase(it);
        }
      }
      // New refusals: cubes whose removal cuts a part off, and are not refused yet.
      std::vector<Cell> removable;
      for (const Cell& y : present) {
        reference::CellSet rest = present;
        rest.erase(y);
        const reference::CellSet part = reference::cutOff(rest);
        if (part.empty()) {
          if (reference::removable(present, y, shape.bounds())) removable.push_back(y);
          continue;
        }
        if (std::any_of(refusals.begin(), refusals.end(),
                        [&](const Refusal& r) { return r.cube == y; })) {
          continue;
        }
        Refusal r{y, part, {}};
        for (const Cell& d : kFaceOffsets) {
          if (part.count(y + d)) r.contacts.push_back(y + d);
        }
        ASSERT_FALSE(r.contacts.empty());
        refusals.push_back(r);
      }
      if (removable.empty()) break;  // stuck (a shape the rules cannot take apart)
      const Cell y = removable[rng.uniformBelow(removable.size())];
      refusals.erase(std::remove_if(refusals.begin(), refusals.end(),
                                    [&](const Refusal& r) { return r.cube == y; }),
                     refusals.end());
      present.erase(y);
    }
  }
  // The check has to meet refusals that end, and many that do not yet.
  EXPECT_GT(freed, 200);
  EXPECT_GT(freedMulti, 30);
  EXPECT_GT(checks, 2000);
}

TEST(SequenceGeneratorTest, SequencesAreLegalOnRandomShapesAndPartialStates) {
  Rng rng(7);
  int checked = 0;
  for (int trial = 0; trial < 80; ++trial) {
    const ShapeMap target = test_support::randomShape(rng, 8 + trial % 40, 3 + trial % 5, "random");
    validateAdmissible(target);
    // A partial state reached legally: a prefix of a sampled sequence.
    AssemblyState empty(target);
    StageSnapshot first(empty);
    SequenceGenerator g0(first);
    const SequenceSample full = g0.sample(rng, kUnit, /*recordOrder=*/true);
    ASSERT_EQ(full.status, PlanStatus::kOk) << "trial " << trial;
    ASSERT_EQ(illegalInOrder(target, {}, full.order), 0) << "trial " << trial;
    const std::size_t prefix = rng.uniformBelow(full.order.size());
    const std::vector<Cell> built(full.order.begin(),
                                  full.order.begin() + static_cast<long>(prefix));
    AssemblyState state(target, built);
    StageSnapshot snapshot(state);
    SequenceGenerator dut(snapshot);
    for (int s = 0; s < 5; ++s) {
      const SequenceSample sample = dut.sample(rng, kUnit, /*recordOrder=*/true);
      ASSERT_EQ(sample.status, PlanStatus::kOk) << "trial " << trial;
      EXPECT_EQ(sample.steps, static_cast<int32_t>(target.size() - prefix));
      EXPECT_EQ(sample.order.front(), sample.first);
      EXPECT_EQ(illegalInOrder(target, built, sample.order), 0) << "trial " << trial;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 400);
}

TEST(SequenceGeneratorTest, CostSumsExpectedTimesOfEachConfiguration) {
  // A wall of two on the ground: first cube k=1 (ground), second k=2 (ground + neighbour).
  const ShapeMap target({{0, 0, 0}, {1, 0, 0}}, "pair");
  AssemblyState state(target);
  StageSnapshot snapshot(state);
  SequenceGenerator dut(snapshot);
  Rng rng(1);
  const SequenceSample s = dut.sample(rng, AttachmentRates{"t", {10, 200, 3000}});
  ASSERT_EQ(s.status, PlanStatus::kOk);
  EXPECT_DOUBLE_EQ(s.cost, 210.0);
  EXPECT_EQ(s.firstConfiguration, 1);
}

TEST(SequenceGeneratorTest, DeadStateIsReportedStuckNotLooped) {
  // Remaining (1,0,0) sits between two assembled cubes: it can never be inserted.
  const ShapeMap target({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "row");
  AssemblyState state(target, {{0, 0, 0}, {2, 0, 0}});
  StageSnapshot snapshot(state);
  SequenceGenerator dut(snapshot);
  Rng rng(3);
  EXPECT_EQ(dut.sample(rng, kUnit).status, PlanStatus::kStuck);
  EXPECT_EQ(dut.sample(rng, kUnit).status, PlanStatus::kStuck);  // and again after restoring
}

TEST(SequenceGeneratorTest, SamplesRepeatForASeed) {
  const ShapeMap target = loadBuiltinShape(*findBuiltinShape("arch"));
  AssemblyState state(target);
  StageSnapshot snapshot(state);
  SequenceGenerator a(snapshot), b(snapshot);
  for (uint64_t seed = 0; seed < 5; ++seed) {
    Rng ra(seed), rb(seed);
    const SequenceSample sa = a.sample(ra, kUnit, true), sb = b.sample(rb, kUnit, true);
    EXPECT_EQ(sa.order, sb.order);
    EXPECT_EQ(sa.cost, sb.cost);
  }
}

using support::chiSquarePValue;

struct DistributionCase {
  const char* name;
  std::vector<Cell> target;
  std::vector<Cell> built;
};

std::vector<DistributionCase> distributionCases() {
  std::vector<DistributionCase> cases = {
      {"block2x2x2",
       {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {0, 0, 1}, {1, 0, 1}, {0, 1, 1}, {1, 1, 1}},
       {}},
      {"arch", {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 2}, {2, 0, 2}, {2, 0, 1}, {2, 0, 0}}, {}},
      {"l_with_overhang",
       {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {2, 1, 0}, {2, 1, 1}, {1, 1, 1}, {0, 1, 1}, {0, 0, 1}},
       {}},
      {"partial_ring",
       {{0, 0, 0},
        {1, 0, 0},
        {2, 0, 0},
        {0, 1, 0},
        {2, 1, 0},
        {0, 2, 0},
        {1, 2, 0},
        {2, 2, 0},
        {1, 0, 1},
        {0, 0, 1}},
       {{0, 0, 0}, {1, 0, 0}}},
  };
  // Random shapes in a small box, partly built along a sampled sequence, 11 cubes left.
  Rng rng(31337);
  for (const char* name : {"random_a", "random_b", "random_c"}) {
    const ShapeMap shape = test_support::randomShape(rng, 24, 4, name);
    AssemblyState empty(shape);
    StageSnapshot snapshot(empty);
    SequenceGenerator generator(snapshot);
    const SequenceSample s = generator.sample(rng, kUnit, /*recordOrder=*/true);
    std::vector<Cell> built(s.order.begin(), s.order.end() - 11);
    cases.push_back({name, shape.cells(), built});
  }
  return cases;
}

TEST(SequenceGeneratorTest, FirstPlacementFollowsTheExactDistribution) {
  constexpr int kSamples = 20000;
  for (const DistributionCase& c : distributionCases()) {
    SCOPED_TRACE(c.name);
    const ShapeMap target(c.target, c.name);
    validateAdmissible(target);
    const reference::CellSet fixed(c.built.begin(), c.built.end());
    double stuck = 0;
    const auto exact = reference::exactFirstPlacement(
        target, fixed, [](Cell) { return 1.0; }, &stuck);
    ASSERT_GE(exact.size(), 2u) << "a case must offer a choice";

    AssemblyState state(target, c.built);
    StageSnapshot snapshot(state);
    SequenceGenerator dut(snapshot);
    Rng rng(deriveSeed(12345, c.name));
    std::map<Cell, int> observed;
    int stuckRuns = 0;
    for (int i = 0; i < kSamples; ++i) {
      const SequenceSample s = dut.sample(rng, kUnit);
      if (s.status == PlanStatus::kOk) {
        ++observed[s.first];
      } else {
        ++stuckRuns;
      }
    }
    EXPECT_EQ(stuck, 0.0);
    EXPECT_EQ(stuckRuns, 0);
    const double p = chiSquarePValue(observed, exact, kSamples - stuckRuns);
    EXPECT_GT(p, 1e-3) << "sampled first placements differ from the exact distribution";
  }
}

TEST(SequenceGeneratorTest, ChiSquareTestDetectsABiasedSampler) {
  // The same samples against the distribution of a sampler that prefers high cubes: the test
  // must reject it, or it could not catch a wrong sampler either.
  constexpr int kSamples = 20000;
  const DistributionCase c = distributionCases()[2];
  const ShapeMap target(c.target, c.name);
  const auto biased = reference::exactFirstPlacement(target, {}, [](Cell x) { return 1.0 + x.z; });
  AssemblyState state(target);
  StageSnapshot snapshot(state);
  SequenceGenerator dut(snapshot);
  Rng rng(99);
  std::map<Cell, int> observed;
  for (int i = 0; i < kSamples; ++i) ++observed[dut.sample(rng, kUnit).first];
  EXPECT_LT(chiSquarePValue(observed, biased, kSamples), 1e-6);
}

TEST(SequenceGeneratorTest, MatchesTheReferenceSamplerOnMediumShapes) {
  // Medium shapes are too big to enumerate; compare the fast sampler's first placements with
  // those of the from-scratch reference sampler (two-sample chi-square test of homogeneity,
  // bins with small expected counts pooled).
  constexpr int kSamples = 1200;
  Rng shapes(4242);
  for (int trial = 0; trial < 3; ++trial) {
    SCOPED_TRACE(trial);
    const ShapeMap target = test_support::randomShape(shapes, 36, 5, "medium");
    validateAdmissible(target);
    // A third of the cubes built, along a sampled sequence.
    AssemblyState empty(target);
    StageSnapshot start(empty);
    SequenceGenerator g0(start);
    const SequenceSample seq = g0.sample(shapes, kUnit, /*recordOrder=*/true);
    ASSERT_EQ(seq.status, PlanStatus::kOk);
    const std::vector<Cell> built(seq.order.begin(),
                                  seq.order.begin() + static_cast<long>(target.size() / 3));
    const AssemblyState state(target, built);
    support::expectFastSamplerMatchesReference(state, kSamples,
                                               deriveSeed(5, static_cast<uint64_t>(trial)),
                                               deriveSeed(6, static_cast<uint64_t>(trial)));
  }
}

TEST(SequenceGeneratorTest, ReuseLeavesNoTrace) {
  // A generator that has sampled many times (and been reset to another stage) gives exactly
  // what a fresh one gives: its undo logs restore every buffer.
  const ShapeMap target = loadBuiltinShape(*findBuiltinShape("shell"));
  AssemblyState empty(target);
  const auto order = findCompletion(empty, 1, 1);
  ASSERT_TRUE(order.has_value());
  AssemblyState half(target, std::vector<Cell>(order->begin(), order->begin() + 200));
  StageSnapshot a(empty), b(half);
  SequenceGenerator used(a);
  for (uint64_t j = 0; j < 30; ++j) {
    Rng rng(j);
    used.sample(rng, kUnit);
  }
  used.reset(b);
  for (uint64_t j = 0; j < 10; ++j) {
    Rng rng(j);
    used.sample(rng, kUnit);
  }
  for (uint64_t j = 100; j < 105; ++j) {
    SequenceGenerator fresh(b);
    Rng r1(j), r2(j);
    EXPECT_EQ(used.sample(r1, kUnit, true).order, fresh.sample(r2, kUnit, true).order);
  }
}

TEST(SequenceGeneratorTest, SwitchingTestsOnAndOffChangesNoSample) {
  // The hot loop takes the rings in once they settle enough draws on a grid (a tunnelled
  // shape), and not on a solid one; the slow path drops the planes where they join little
  // (the hand, half built, whose cuts are fingers and a thumb). Either way every sample is
  // the same as a fresh generator's.
  const AssemblyState sponge(loadShape("sponge:2"));
  const AssemblyState pyramid(loadShape("pyramid"));
  const ShapeMap handShape = loadShape("hand");
  const auto order = findCompletion(AssemblyState(handShape), 5, 1);
  ASSERT_TRUE(order.has_value());
  const AssemblyState hand(handShape, std::vector<Cell>(order->begin(), order->begin() + 300));
  const StageSnapshot tunnelled(sponge), solid(pyramid), fingers(hand);
  SequenceGenerator used(tunnelled);
  SequenceGenerator usedSolid(solid);
  SequenceGenerator usedFingers(fingers);
  for (uint64_t j = 0; j < 1500; ++j) {  // the planes are judged on their first 1024 tries
    Rng r1(j), r2(j), r3(j);
    used.sample(r1, kUnit);
    if (j < 6) usedSolid.sample(r2, kUnit);
    usedFingers.sample(r3, kUnit);
  }
  EXPECT_TRUE(used.ringsInLoop());
  EXPECT_TRUE(used.planesOn());
  EXPECT_FALSE(usedSolid.ringsInLoop());
  EXPECT_FALSE(usedFingers.planesOn());
  for (uint64_t j = 100; j < 104; ++j) {
    SequenceGenerator fresh(tunnelled);
    SequenceGenerator freshFingers(fingers);
    ASSERT_FALSE(fresh.ringsInLoop());
    ASSERT_TRUE(freshFingers.planesOn());
    Rng r1(j), r2(j), r3(j), r4(j);
    EXPECT_EQ(used.sample(r1, kUnit, true).order, fresh.sample(r2, kUnit, true).order);
    EXPECT_EQ(usedFingers.sample(r3, kUnit, true).order,
              freshFingers.sample(r4, kUnit, true).order);
  }
}

TEST(SequenceGeneratorTest, BatchesGiveWhatSingleSamplesGive) {
  // Samples stepped together share nothing but the connectivity checker's scratch: each sample
  // is what sample() gives with its own generator, for every batch size, on shapes with
  // cavities (the vault, opened by removals), loops (the arch), a partial state and a dead one.
  std::vector<std::pair<std::string, AssemblyState>> cases;
  for (const char* name : {"vault", "arch", "shell"}) {
    cases.emplace_back(name, AssemblyState(loadBuiltinShape(*findBuiltinShape(name))));
  }
  const AssemblyState& shell = cases.back().second;
  const auto order = findCompletion(shell, 2, 1);
  ASSERT_TRUE(order.has_value());
  cases.emplace_back("shell half",
                     AssemblyState(shell.target(), {order->begin(), order->begin() + 150}));
  cases.emplace_back("dead row", AssemblyState(ShapeMap({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "row"),
                                               {{0, 0, 0}, {2, 0, 0}}));
  for (const auto& [name, state] : cases) {
    const StageSnapshot snapshot(state);
    SequenceGenerator single(snapshot), batched(snapshot);
    // Up to more than two of the generator's batches, so that pairs and a lone sample mix.
    for (int lanes = 1; lanes <= 2 * SequenceGenerator::kBatch + 1; ++lanes) {
      for (uint64_t round = 0; round < 3; ++round) {
        std::vector<Rng> rngs;
        std::vector<SequenceSample> expected;
        for (int l = 0; l < lanes; ++l) {
          const uint64_t seed = deriveSeed(round, static_cast<uint64_t>(10 * lanes + l));
          rngs.emplace_back(seed);
          Rng rng(seed);
          expected.push_back(single.sample(rng, kUnit));
        }
        std::vector<SequenceSample> got(static_cast<std::size_t>(lanes));
        batched.sampleBatch(rngs, kUnit, got);
        for (int l = 0; l < lanes; ++l) {
          const SequenceSample& e = expected[static_cast<std::size_t>(l)];
          const SequenceSample& g = got[static_cast<std::size_t>(l)];
          EXPECT_EQ(g.status, e.status) << name << " lanes " << lanes << " lane " << l;
          EXPECT_EQ(g.steps, e.steps) << name << " lanes " << lanes << " lane " << l;
          if (e.status != PlanStatus::kOk) continue;
          EXPECT_EQ(g.first, e.first) << name << " lanes " << lanes << " lane " << l;
          EXPECT_EQ(g.cost, e.cost) << name << " lanes " << lanes << " lane " << l;
          EXPECT_EQ(g.firstConfiguration, e.firstConfiguration) << name;
        }
      }
    }
    if (name == "dead row") {
      Rng rng(5);
      EXPECT_EQ(batched.sample(rng, kUnit).status, PlanStatus::kStuck);
    } else {
      Rng rng(5);
      EXPECT_EQ(batched.sample(rng, kUnit).status, PlanStatus::kOk) << name;
    }
  }
}

}  // namespace
}  // namespace swarmbuild
