// The calibrated estimate of the time left (planner/calibrated_estimate): its 95 % interval
// holds the truth about 95 % of the time under the paper's Gillespie process, where the paper's
// interval does not; it draws from its own streams and repeats for a seed.
#include "planner/calibrated_estimate.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "planner/random.hpp"
#include "world/arrival_model.hpp"
#include "world/online_assembly.hpp"

#include <gtest/gtest.h>
#include <boost/math/distributions/binomial.hpp>

#include <cmath>
#include <span>
#include <string_view>
#include <utility>
#include <vector>

namespace swarmbuild {
namespace {

ShapeMap builtin(std::string_view name) { return loadBuiltinShape(*findBuiltinShape(name)); }

CalibratedEstimateConfig switchedOn() {
  CalibratedEstimateConfig on;
  on.enabled = true;
  return on;
}

AssemblyRun assemble(const ShapeMap& target, uint64_t seed, const AttachmentRates& rates,
                     CalibratedEstimateConfig calibrated = switchedOn()) {
  GillespieArrivals arrivals;
  OnlineAssembly dut(AssemblyState(target), SamplingPlanner(PlannerConfig{}, rates), rates,
                     arrivals, seed);
  dut.setCalibratedEstimate(calibrated);
  return dut.run();
}

struct Hits {
  int trials = 0;
  int paper = 0;       // the truth inside [gammaLow, gammaHigh]
  int calibrated = 0;  // the truth inside [calibrated low, high]
};

// One stage per run, drawn uniformly from its own stream, so that the trials are independent
// (the stages of one run share their truth).
Hits coverage(const ShapeMap& target, const AttachmentRates& rates, int runs) {
  Hits h;
  Rng pick(deriveSeed(77, "stage pick"));
  for (int seed = 1; seed <= runs; ++seed) {
    const AssemblyRun run = assemble(target, static_cast<uint64_t>(seed), rates);
    EXPECT_TRUE(run.complete);
    const StageRecord& s = run.stages[pick.uniformBelow(run.stages.size())];
    const double truth = toSeconds(run.totalTime - s.t);
    EXPECT_TRUE(s.calibrated.valid && s.estimate.valid);
    ++h.trials;
    h.paper += (truth >= s.estimate.gammaLow && truth <= s.estimate.gammaHigh) ? 1 : 0;
    h.calibrated += (truth >= s.calibrated.low && truth <= s.calibrated.high) ? 1 : 0;
  }
  return h;
}

// The 0.1 % and 99.9 % quantiles of Binomial(n, 0.95): a band a 95 % interval's hit count
// falls outside with probability under 0.002.
std::pair<int, int> band(int n) {
  const boost::math::binomial_distribution<double> b(n, 0.95);
  return {static_cast<int>(boost::math::quantile(b, 0.001)),
          static_cast<int>(boost::math::quantile(boost::math::complement(b, 0.001)))};
}

TEST(CalibratedEstimateTest, IntervalHoldsTheTruthNinetyFivePercentOfTheTime) {
  const ShapeMap wall = builtin("wall");
  for (const AttachmentRates& rates :
       {AttachmentRates::experimental(), AttachmentRates::testCase(1), AttachmentRates::testCase(2),
        AttachmentRates::testCase(3)}) {
    const Hits h = coverage(wall, rates, 100);
    const auto [lo, hi] = band(h.trials);
    EXPECT_GE(h.calibrated, lo) << rates.name << ": " << h.calibrated << " of " << h.trials;
    EXPECT_LE(h.calibrated, hi) << rates.name << ": " << h.calibrated << " of " << h.trials;
    if (rates.name == "case1") {
      // The paper's interval, on the same stages, is far outside the band: the test can fail.
      EXPECT_LT(h.paper, lo) << h.paper << " of " << h.trials;
    }
  }
}

TEST(CalibratedEstimateTest, RepeatsForASeedAndLeavesThePlacementsAlone) {
  const ShapeMap wall = builtin("wall");
  const AttachmentRates rates = AttachmentRates::testCase(3);
  const AssemblyRun a = assemble(wall, 5, rates);
  const AssemblyRun b = assemble(wall, 5, rates);
  CalibratedEstimateConfig off;
  off.enabled = false;
  const AssemblyRun c = assemble(wall, 5, rates, off);
  ASSERT_EQ(a.stages.size(), b.stages.size());
  ASSERT_EQ(a.placements.size(), c.placements.size());
  for (std::size_t i = 0; i < a.stages.size(); ++i) {
    EXPECT_TRUE(a.stages[i].calibrated.valid);
    EXPECT_FALSE(c.stages[i].calibrated.valid);
    EXPECT_EQ(a.stages[i].calibrated.expected, b.stages[i].calibrated.expected);
    EXPECT_EQ(a.stages[i].calibrated.low, b.stages[i].calibrated.low);
    EXPECT_EQ(a.stages[i].calibrated.high, b.stages[i].calibrated.high);
    EXPECT_LE(a.stages[i].calibrated.low, a.stages[i].calibrated.expected);
    EXPECT_LE(a.stages[i].calibrated.expected, a.stages[i].calibrated.high);
  }
  for (std::size_t i = 0; i < a.placements.size(); ++i) {
    EXPECT_EQ(a.placements[i].cell, c.placements[i].cell);
    EXPECT_EQ(a.placements[i].t, c.placements[i].t);
  }
}

TEST(CalibratedEstimateTest, LastStageIsOneExponentialWait) {
  // One cube left with one site of k = 1: the time left is Exp(1 / E[1]) exactly.
  const ShapeMap wall = builtin("wall");
  std::vector<Cell> built(wall.cells().begin(), wall.cells().end());
  Candidate site;
  site.cell = built.back();
  built.pop_back();
  const AssemblyState state(wall, built);
  site.configuration = state.configuration(site.cell);
  const AttachmentRates rates = AttachmentRates::experimental();
  CalibratedEstimator dut;
  const CalibratedEstimate e =
      dut.estimate(state, std::span(&site, 1), 1, PlannerConfig{}, rates, 1);
  ASSERT_TRUE(e.valid);
  const double mean = rates.expectedTime(site.configuration);
  EXPECT_NEAR(e.expected, std::log(2.0) * mean, 1e-6 * mean);  // the median
  EXPECT_NEAR(e.low, -std::log(0.975) * mean, 1e-6 * mean);
  EXPECT_NEAR(e.high, -std::log(0.025) * mean, 1e-6 * mean);
  EXPECT_FALSE(dut.estimate(state, {}, 0, PlannerConfig{}, rates, 1).valid);
}

TEST(CalibratedEstimateTest, RefusesASequenceCountOutOfRange) {
  CalibratedEstimateConfig bad;
  bad.paths = 0;
  try {
    bad.validate();
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--calibrated-paths 0: expected 1 to 1024 paths");
  }
}

}  // namespace
}  // namespace swarmbuild
