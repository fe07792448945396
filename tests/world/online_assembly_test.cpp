// The on-line loop: every built-in shape completes legally, runs repeat for a seed, on-line
// changes, and the paper's Gillespie arrival model.
#include "world/online_assembly.hpp"

#include "maps/builtin_shapes.hpp"
#include "tests/support/reference_rules.hpp"
#include "world/arrival_model.hpp"
#include "world/bus/messages.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>
#include <boost/math/distributions/chi_squared.hpp>

#include <cmath>
#include <map>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace swarmbuild {
namespace {

ShapeMap builtin(std::string_view name) { return loadBuiltinShape(*findBuiltinShape(name)); }

AssemblyRun assemble(const ShapeMap& target, uint64_t seed, PlannerConfig config = {},
                     const std::vector<ScheduledChange>& changes = {},
                     AttachmentRates rates = AttachmentRates::experimental()) {
  GillespieArrivals arrivals;
  OnlineAssembly dut(AssemblyState(target), SamplingPlanner(config, rates), rates, arrivals, seed);
  for (const ScheduledChange& c : changes) dut.schedule(c);
  return dut.run();
}

// Replays a run's placements with the oracle; returns the number of illegal ones.
int illegalPlacements(const ShapeMap& target, const AssemblyRun& run) {
  reference::CellSet built;
  int illegal = 0;
  for (const PlacementRecord& p : run.placements) {
    if (!reference::legalPlacement(built, target, p.cell)) ++illegal;
    if (p.configuration != reference::occupiedFaces(built, p.cell)) ++illegal;
    built.insert(p.cell);
  }
  return illegal;
}

class EveryBuiltinShape : public ::testing::TestWithParam<std::string> {};

TEST_P(EveryBuiltinShape, CompletesLegallyWithTheDefaults) {
  const ShapeMap target = builtin(GetParam());
  const AssemblyRun run = assemble(target, 1);
  EXPECT_TRUE(run.complete);
  EXPECT_FALSE(run.stuck);
  ASSERT_EQ(run.placements.size(), target.size());
  EXPECT_EQ(illegalPlacements(target, run), 0);
  SimTime last = 0;
  for (const PlacementRecord& p : run.placements) {
    EXPECT_GE(p.t, last);
    last = p.t;
  }
  EXPECT_EQ(run.totalTime, last);
  EXPECT_EQ(run.stages.size(), target.size());
}

std::vector<std::string> builtinNames() {
  std::vector<std::string> names;
  for (const BuiltinShape& s : builtinShapes()) names.emplace_back(s.name);
  return names;
}

INSTANTIATE_TEST_SUITE_P(Builtins, EveryBuiltinShape, ::testing::ValuesIn(builtinNames()),
                         [](const auto& param) { return param.param; });

TEST(OnlineAssemblyTest, SameSeedSameRun) {
  const ShapeMap target = builtin("arch");
  const AssemblyRun a = assemble(target, 77), b = assemble(target, 77), c = assemble(target, 78);
  ASSERT_EQ(a.placements.size(), b.placements.size());
  bool differs = false;
  for (std::size_t i = 0; i < a.placements.size(); ++i) {
    EXPECT_EQ(a.placements[i].cell, b.placements[i].cell);
    EXPECT_EQ(a.placements[i].t, b.placements[i].t);
    differs |= a.placements[i].cell != c.placements[i].cell;
  }
  EXPECT_TRUE(differs);
}

TEST(OnlineAssemblyTest, HeuristicsOrderAsInThePaperWhenOneConfigurationIsExpensive) {
  // The paper's section 6.1 finding on the hand with case 2 (k = 2 costs 100 s): quickest
  // paths is fastest and avoids the expensive configuration; most paths seeks it out. Means
  // of 24 runs at fixed seeds. Over 100 other seeds a run's time has a standard deviation of
  // about 370 s, so the mean of 24 has a standard error of 75 s, and the k = 2 count one of
  // under 2. The means measured over those seeds: quickest 3511 s and 135 k = 2
  // placements, random 3893 s and 148, most 4675 s and 182. So the differences below are 3.5
  // or more standard errors of a difference: another random stream keeps them.
  const ShapeMap hand = builtin("hand");
  constexpr int kRuns = 24;
  std::map<SiteHeuristic, double> time;
  std::map<SiteHeuristic, double> expensive;
  for (SiteHeuristic h : {SiteHeuristic::kQuickest, SiteHeuristic::kRandom, SiteHeuristic::kMost}) {
    for (uint64_t seed = 1; seed <= kRuns; ++seed) {
      const AssemblyRun run = assemble(hand, seed, {40, 4, h}, {}, AttachmentRates::testCase(2));
      ASSERT_TRUE(run.complete);
      time[h] += toSeconds(run.totalTime) / kRuns;
      expensive[h] += static_cast<double>(run.configurationCounts[1]) / kRuns;
    }
  }
  EXPECT_LT(time[SiteHeuristic::kQuickest], time[SiteHeuristic::kRandom]);
  EXPECT_GT(time[SiteHeuristic::kMost], time[SiteHeuristic::kRandom]);
  EXPECT_LT(expensive[SiteHeuristic::kQuickest], expensive[SiteHeuristic::kRandom]);
  EXPECT_GT(expensive[SiteHeuristic::kMost], expensive[SiteHeuristic::kRandom]);
}

TEST(OnlineAssemblyTest, RetargetToALargerShapeTakesEffect) {
  // Start on a 3-long wall; after 2 placements the target becomes the 8x4 wall.
  const ShapeMap small({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "small");
  const ShapeMap wall = builtin("wall");
  const AssemblyRun run = assemble(small, 5, {}, {{2, wall, std::nullopt}});
  ASSERT_EQ(run.changes.size(), 1u);
  EXPECT_TRUE(run.changes[0].accepted) << run.changes[0].reason;
  EXPECT_TRUE(run.complete);
  EXPECT_EQ(run.placements.size(), wall.size());
  EXPECT_EQ(run.finalTarget, "wall");
  EXPECT_EQ(illegalPlacements(wall, run), 0);
}

TEST(OnlineAssemblyTest, RetargetThatDropsABuiltCubeIsRefused) {
  const ShapeMap wall = builtin("wall");
  const ShapeMap other({{20, 20, 0}}, "elsewhere");
  const AssemblyRun run = assemble(wall, 5, {}, {{3, other, std::nullopt}});
  ASSERT_EQ(run.changes.size(), 1u);
  EXPECT_FALSE(run.changes[0].accepted);
  EXPECT_NE(run.changes[0].reason.find("is not part of it"), std::string::npos)
      << run.changes[0].reason;
  EXPECT_TRUE(run.complete);
  EXPECT_EQ(run.finalTarget, "wall");
}

TEST(OnlineAssemblyTest, RetargetThatCannotBeCompletedIsRefused) {
  // Built: both ends of a row. The new target fills the gap between them: never insertable.
  const ShapeMap ends({{0, 0, 0}, {2, 0, 0}}, "ends");
  const ShapeMap row({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "row");
  const AssemblyRun run = assemble(ends, 5, {}, {{2, row, std::nullopt}});
  ASSERT_EQ(run.changes.size(), 1u);
  EXPECT_FALSE(run.changes[0].accepted);
  EXPECT_NE(run.changes[0].reason.find("no assembly sequence"), std::string::npos);
  EXPECT_TRUE(run.complete);
  EXPECT_EQ(run.placements.size(), 2u);
}

TEST(OnlineAssemblyTest, NewRatesTakeEffectAtTheNextStage) {
  const ShapeMap wall = builtin("wall");
  const AttachmentRates slow{"slow", {100, 100, 100}};
  const AssemblyRun run = assemble(wall, 9, {}, {{16, std::nullopt, slow}});
  ASSERT_TRUE(run.complete);
  ASSERT_EQ(run.changes.size(), 1u);
  EXPECT_EQ(run.changes[0].kind, "rates");
  const double before = toSeconds(run.placements[15].t) / 16;
  const double after = toSeconds(run.totalTime - run.placements[15].t) / 16;
  EXPECT_GT(after, 10 * before);
}

TEST(OnlineAssemblyTest, EstimatesAreRecordedAndCoverageMeasured) {
  const AssemblyRun run = assemble(builtin("hand"), 3);
  ASSERT_TRUE(run.complete);
  const EstimateCoverage coverage = measureCoverage(run);
  EXPECT_EQ(coverage.stages, static_cast<int>(run.stages.size()));
  // The first stage's arrival interval holds the true total (a single run: a loose check).
  const TimeEstimate& first = run.stages.front().estimate;
  EXPECT_LT(first.gammaLow, toSeconds(run.totalTime));
  EXPECT_GT(first.gammaHigh, toSeconds(run.totalTime));
  EXPECT_GT(coverage.gamma, 0.5);
}

TEST(OnlineAssemblyTest, ItsMessagesAreThoseOfAPlannerNodeAndItsReporter) {
  // The event log of a run: the start records, then per stage its site set and the arrival's
  // report, each change as a request and a status, and a final status; stamped in order.
  const ShapeMap row({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}, "row");
  GillespieArrivals arrivals;
  const AttachmentRates rates = AttachmentRates::experimental();
  OnlineAssembly dut(AssemblyState(row), SamplingPlanner({}, rates), rates, arrivals, 5);
  dut.schedule({1, std::nullopt, AttachmentRates::testCase(1)});
  std::string events;
  std::vector<std::size_t> progress;
  SimTime last = 0;
  AssemblyWatch watch;
  watch.onMessage = [&](SimTime t, const Message& m) {
    EXPECT_GE(t, last);
    last = t;
    std::string_view channel = channelOf(m);
    channel.remove_prefix(std::string_view("SWARMBUILD_").size());
    if (!events.empty()) events += ' ';
    events += channel;
    if (const auto* sites = std::get_if<SiteSet>(&m)) {
      EXPECT_EQ(sites->seed, stageSeed(5, sites->epoch));
      events += fmt::format(":{}", sites->epoch);
    }
    if (const auto* report = std::get_if<PlacementReport>(&m)) {
      EXPECT_EQ(report->reporter, "arrivals");
      events += fmt::format(":{}", report->seq);
    }
    if (const auto* status = std::get_if<PlannerStatus>(&m)) {
      events += fmt::format(":{}", toString(status->state));
    }
  };
  watch.onProgress = [&progress](std::size_t built) { progress.push_back(built); };
  const AssemblyRun run = dut.run(watch);
  EXPECT_EQ(events,
            "STATUS:starting TARGET CENSUS SITES:0 PLACEMENT:1 RATES STATUS:running SITES:1 "
            "PLACEMENT:2 SITES:2 PLACEMENT:3 STATUS:complete");
  EXPECT_EQ(progress, (std::vector<std::size_t>{1, 2, 3}));
  ASSERT_EQ(run.placements.size(), 3u);
  ASSERT_EQ(run.changes.size(), 1u);
  EXPECT_EQ(run.changes[0].kind, "rates");
  EXPECT_TRUE(run.changes[0].accepted);
  EXPECT_EQ(dut.transportRecord().stopReason, StopReason::kComplete);
  EXPECT_EQ(dut.transportRecord().placements.size(), 3u);
  EXPECT_TRUE(dut.state().complete());
}

TEST(GillespieArrivalsTest, SitesAreDrawnInProportionToTheirRates) {
  // Three sites of configuration 1, 2 and 3 with E = 4, 2, 1 s: rates 1/4, 1/2, 1 per second.
  const ShapeMap target({{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 1, 0}, {2, 0, 0}, {5, 0, 0}},
                        "sites");
  const AssemblyState state(target, {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}});
  std::vector<Candidate> sites(3);
  sites[0].cell = {5, 0, 0};  // the ground only
  sites[1].cell = {2, 0, 0};  // the ground and (1,0,0)
  sites[2].cell = {1, 1, 0};  // the ground, (1,0,0) and (0,1,0)
  for (int i = 0; i < 3; ++i) ASSERT_EQ(state.configuration(sites[i].cell), i + 1);
  const AttachmentRates rates{"t", {4, 2, 1}};
  GillespieArrivals dut;
  Rng rng(2024);
  constexpr int kDraws = 40000;
  int counts[3] = {0, 0, 0};
  double delay = 0;
  for (int i = 0; i < kDraws; ++i) {
    const Arrival a = dut.next(sites, state, rates, rng);
    ++counts[a.site];
    delay += a.delay;
  }
  const double total = 0.25 + 0.5 + 1.0;
  const double p[3] = {0.25 / total, 0.5 / total, 1.0 / total};
  double statistic = 0;
  for (int i = 0; i < 3; ++i) {
    statistic += std::pow(counts[i] - p[i] * kDraws, 2) / (p[i] * kDraws);
  }
  const double pValue =
      boost::math::cdf(boost::math::complement(boost::math::chi_squared(2), statistic));
  EXPECT_GT(pValue, 1e-3);
  // Mean delay 1 / total; its standard error is (1 / total) / sqrt(n).
  const double mean = delay / kDraws;
  EXPECT_NEAR(mean, 1 / total, 4 * (1 / total) / std::sqrt(kDraws));
}

}  // namespace
}  // namespace swarmbuild
