#pragma once
// The fast sampler (Algorithm 1) against the reference sampler from one state: their first
// placements over many samples, and a homogeneity test that they are drawn alike.
#include "planner/assembly_state.hpp"
#include "planner/random.hpp"
#include "planner/sequence_generator.hpp"
#include "tests/support/chi_square.hpp"
#include "tests/support/reference_sampler.hpp"

#include <gtest/gtest.h>

#include <map>
#include <utility>

namespace swarmbuild::support {

/// Draws `samples` first placements from `state` (its target, its built cubes fixed, its world)
/// with the fast sampler (stream `fastSeed`) and the reference one (`referenceSeed`), and
/// expects them alike (homogeneity p > 1e-3, at least two bins, a choice of three cells).
inline void expectFastSamplerMatchesReference(const AssemblyState& state, int samples,
                                              uint64_t fastSeed, uint64_t referenceSeed) {
  const AttachmentRates unit{"unit", {1, 1, 1}};
  const StageSnapshot snapshot(state);
  SequenceGenerator dut(snapshot);
  const reference::CellSet fixed(state.assembled().begin(), state.assembled().end());
  std::map<Cell, std::pair<int, int>> counts;  // cell -> (fast, reference)
  Rng fastRng(fastSeed);
  Rng referenceRng(referenceSeed);
  for (int i = 0; i < samples; ++i) {
    const SequenceSample s = dut.sample(fastRng, unit);
    ASSERT_EQ(s.status, PlanStatus::kOk);
    ++counts[s.first].first;
    const auto r =
        reference::sampleFirstPlacement(state.target(), fixed, referenceRng, state.world());
    ASSERT_TRUE(r.has_value());
    ++counts[*r].second;
  }
  ASSERT_GE(counts.size(), 3u) << "the state must offer a choice";
  int bins = 0;
  const double p = homogeneityPValue(counts, &bins);
  ASSERT_GE(bins, 2);
  EXPECT_GT(p, 1e-3) << "fast and reference first placements differ (" << bins << " bins)";
}

}  // namespace swarmbuild::support
