// Algorithm 2: counts, heuristics, determinism, stuck reporting, and the time estimate.
#include "planner/sampling_planner.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "planner/time_estimate.hpp"

#include <gtest/gtest.h>
#include <boost/math/distributions/gamma.hpp>

#include <cmath>
#include <set>

namespace swarmbuild {
namespace {

ShapeMap builtin(const char* name) { return loadBuiltinShape(*findBuiltinShape(name)); }

TEST(SamplingPlannerTest, CountsEverySampleOnce) {
  const SamplingPlanner dut({40, 4, SiteHeuristic::kQuickest}, AttachmentRates::experimental());
  const StagePlan plan = dut.plan(AssemblyState(builtin("hand")), 11);
  ASSERT_EQ(plan.status, PlanStatus::kOk);
  int counted = 0;
  for (const Candidate& c : plan.candidates) counted += c.count;
  EXPECT_EQ(counted + plan.failedSamples, 40);
  EXPECT_EQ(plan.failedSamples, 0);
  EXPECT_EQ(plan.sites.size(), std::min<std::size_t>(4, plan.candidates.size()));
  EXPECT_TRUE(plan.estimate.valid);
}

TEST(SamplingPlannerTest, QuickestTakesTheLowestMeanCosts) {
  // The paper's heuristic alone (joint safety may pass over a cheap candidate).
  const SamplingPlanner dut({60, 3, SiteHeuristic::kQuickest, 0, SiteSafety::kNone},
                            AttachmentRates::testCase(1));
  const StagePlan plan = dut.plan(AssemblyState(builtin("wall")), 5);
  ASSERT_GE(plan.candidates.size(), 4u);
  double worstChosen = 0;
  for (const Candidate& s : plan.sites) worstChosen = std::max(worstChosen, s.meanCost());
  std::set<Cell> chosen;
  for (const Candidate& s : plan.sites) chosen.insert(s.cell);
  for (const Candidate& c : plan.candidates) {
    if (!chosen.count(c.cell)) {
      EXPECT_GE(c.meanCost(), worstChosen);
    }
  }
}

TEST(SamplingPlannerTest, MostTakesTheMostSampled) {
  const SamplingPlanner dut({60, 3, SiteHeuristic::kMost, 0, SiteSafety::kNone},
                            AttachmentRates::experimental());
  const StagePlan plan = dut.plan(AssemblyState(builtin("wall")), 5);
  ASSERT_GE(plan.candidates.size(), 4u);
  int fewestChosen = 1 << 30;
  std::set<Cell> chosen;
  for (const Candidate& s : plan.sites) {
    fewestChosen = std::min(fewestChosen, s.count);
    chosen.insert(s.cell);
  }
  for (const Candidate& c : plan.candidates) {
    if (!chosen.count(c.cell)) {
      EXPECT_LE(c.count, fewestChosen);
    }
  }
}

TEST(SamplingPlannerTest, RandomIsUniformAmongCandidates) {
  // Over many stage seeds, among stages that found all 8 possible first cubes of the wall
  // (any ground cube), each is chosen about equally often.
  const SamplingPlanner dut({600, 1, SiteHeuristic::kRandom}, AttachmentRates::experimental());
  const AssemblyState state(builtin("wall"));
  std::map<Cell, int> picks;
  int stages = 0;
  for (int seed = 0; seed < 1000; ++seed) {
    const StagePlan plan = dut.plan(state, static_cast<uint64_t>(seed));
    ASSERT_LE(plan.candidates.size(), 8u);
    if (plan.candidates.size() < 8) continue;
    ++stages;
    ++picks[plan.sites.at(0).cell];
  }
  ASSERT_GT(stages, 500);
  ASSERT_EQ(picks.size(), 8u);
  double statistic = 0;
  for (const auto& [cell, n] : picks) statistic += std::pow(n - stages / 8.0, 2) / (stages / 8.0);
  // chi-square, 7 degrees of freedom, p = 0.001 critical value 24.32.
  EXPECT_LT(statistic, 24.32);
}

TEST(SamplingPlannerTest, SameSeedSamePlan) {
  const SamplingPlanner dut({40, 4, SiteHeuristic::kQuickest}, AttachmentRates::experimental());
  const AssemblyState state(builtin("eiffel"));
  const StagePlan a = dut.plan(state, 42), b = dut.plan(state, 42), c = dut.plan(state, 43);
  ASSERT_EQ(a.candidates.size(), b.candidates.size());
  for (std::size_t i = 0; i < a.candidates.size(); ++i) {
    EXPECT_EQ(a.candidates[i].cell, b.candidates[i].cell);
    EXPECT_EQ(a.candidates[i].count, b.candidates[i].count);
    EXPECT_EQ(a.candidates[i].totalCost, b.candidates[i].totalCost);
  }
  bool differs = a.candidates.size() != c.candidates.size();
  for (std::size_t i = 0; !differs && i < a.candidates.size(); ++i) {
    differs = a.candidates[i].count != c.candidates[i].count ||
              a.candidates[i].totalCost != c.candidates[i].totalCost;
  }
  EXPECT_TRUE(differs) << "another seed should sample differently";
}

TEST(SamplingPlannerTest, ResultsDoNotDependOnTheThreadCount) {
  const AssemblyState state(builtin("cantilever"));
  std::vector<StagePlan> plans;
  for (int threads : {1, 2, 3, 8}) {
    const SamplingPlanner dut({40, 4, SiteHeuristic::kQuickest, threads},
                              AttachmentRates::experimental());
    EXPECT_EQ(dut.threads(), threads);
    plans.push_back(dut.plan(state, 99));
    EXPECT_EQ(dut.statistics().samples, 40u);
  }
  for (const StagePlan& p : plans) {
    ASSERT_EQ(p.candidates.size(), plans[0].candidates.size());
    for (std::size_t i = 0; i < p.candidates.size(); ++i) {
      EXPECT_EQ(p.candidates[i].cell, plans[0].candidates[i].cell);
      EXPECT_EQ(p.candidates[i].count, plans[0].candidates[i].count);
      EXPECT_EQ(p.candidates[i].totalCost, plans[0].candidates[i].totalCost);
    }
    ASSERT_EQ(p.sites.size(), plans[0].sites.size());
    for (std::size_t i = 0; i < p.sites.size(); ++i)
      EXPECT_EQ(p.sites[i].cell, plans[0].sites[i].cell);
  }
}

TEST(SamplingPlannerTest, KeepsWorkingAcrossStagesAndTargets) {
  // The same planner (reused scratch space) plans a new target with another grid correctly.
  const SamplingPlanner dut({20, 2, SiteHeuristic::kMost, 2}, AttachmentRates::experimental());
  const StagePlan a = dut.plan(AssemblyState(builtin("hand")), 1);
  const StagePlan b = dut.plan(AssemblyState(builtin("wall")), 1);
  const SamplingPlanner fresh({20, 2, SiteHeuristic::kMost, 2}, AttachmentRates::experimental());
  const StagePlan c = fresh.plan(AssemblyState(builtin("wall")), 1);
  EXPECT_EQ(a.status, PlanStatus::kOk);
  ASSERT_EQ(b.candidates.size(), c.candidates.size());
  for (std::size_t i = 0; i < b.candidates.size(); ++i) {
    EXPECT_EQ(b.candidates[i].cell, c.candidates[i].cell);
    EXPECT_EQ(b.candidates[i].count, c.candidates[i].count);
  }
}

TEST(SamplingPlannerTest, DeadStateIsStuck) {
  const ShapeMap target({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "row");
  const SamplingPlanner dut({10, 2, SiteHeuristic::kQuickest}, AttachmentRates::experimental());
  const StagePlan plan = dut.plan(AssemblyState(target, {{0, 0, 0}, {2, 0, 0}}), 1);
  EXPECT_EQ(plan.status, PlanStatus::kStuck);
  EXPECT_EQ(plan.failedSamples, 10);
  EXPECT_FALSE(findCompletion(AssemblyState(target, {{0, 0, 0}, {2, 0, 0}}), 1, 20));
}

TEST(SamplingPlannerTest, CompleteStateIsComplete) {
  const ShapeMap target({{0, 0, 0}}, "one");
  const SamplingPlanner dut({10, 2, SiteHeuristic::kQuickest}, AttachmentRates::experimental());
  EXPECT_EQ(dut.plan(AssemblyState(target, {{0, 0, 0}}), 1).status, PlanStatus::kComplete);
}

TEST(SamplingPlannerTest, RejectsBadConfig) {
  try {
    PlannerConfig{0, 4, SiteHeuristic::kMost}.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--samples 0: expected at least 1 sample");
  }
  try {
    PlannerConfig{4, 0, SiteHeuristic::kMost}.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--sites 0: expected at least 1 site");
  }
  try {
    PlannerConfig{4, 1, SiteHeuristic::kMost, -1}.validate();
    FAIL();
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--threads -1: expected 0 (one per core) to 256");
  }
  try {
    parseSiteHeuristic("fastest");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("expected quickest, most or random"), std::string::npos);
  }
}

TEST(AttachmentRatesTest, ParsesNamesAndNumbers) {
  EXPECT_EQ(AttachmentRates::parse("case2").expected, (std::array<double, 3>{1, 100, 1}));
  EXPECT_EQ(AttachmentRates::parse("2.5,3,0.5").expected, (std::array<double, 3>{2.5, 3, 0.5}));
  EXPECT_EQ(AttachmentRates::parse("experimental").name, "experimental");
  for (const char* bad :
       {"", "fast", "1,2", "1,2,3,4", "1,-2,3", "1,x,3", "1,,3", "0,1,1", "1,2,inf"}) {
    SCOPED_TRACE(bad);
    EXPECT_THROW(AttachmentRates::parse(bad), Error);
  }
}

TEST(TimeEstimateTest, MatchesTheFormulas) {
  // Two sites, means 100 s and 300 s: rate 1/100 + 1/300 = 1/75.
  const SiteCostStats sites[] = {{4, 100.0, 16.0}, {1, 300.0, 0.0}};
  const TimeEstimate e = estimateTimeRemaining(sites, 10, 25.0);
  ASSERT_TRUE(e.valid);
  EXPECT_NEAR(e.expected, 75.0, 1e-9);
  // Var(rate) = (16/4)/100^4 + (25/1)/300^4; sd(T) = sqrt(Var(rate)) / rate^2.
  const double varRate = 4.0 / 1e8 + 25.0 / 8.1e9;
  const double sd = std::sqrt(varRate) * 75.0 * 75.0;
  EXPECT_NEAR(e.normalLow, 75.0 - 1.96 * sd, 1e-9);
  EXPECT_NEAR(e.normalHigh, 75.0 + 1.96 * sd, 1e-9);
  const boost::math::gamma_distribution<double> lo(10, e.normalLow / 10), hi(10, e.normalHigh / 10);
  EXPECT_NEAR(e.gammaLow, boost::math::quantile(lo, 0.025), 1e-9);
  EXPECT_NEAR(e.gammaHigh, boost::math::quantile(hi, 0.975), 1e-9);
  EXPECT_LT(e.gammaLow, e.normalLow);
  EXPECT_GT(e.gammaHigh, e.normalHigh);
  EXPECT_FALSE(estimateTimeRemaining({}, 10, 1.0).valid);
}

}  // namespace
}  // namespace swarmbuild
