// Planner speed (issue: two orders of magnitude past the paper-literal method, linear in the
// structure). Run through scripts/bench.sh, which builds in Release and writes the table.
#include "bench/literal_planner.hpp"
#include "maps/shape_io.hpp"
#include "planner/random.hpp"
#include "planner/sampling_planner.hpp"
#include "world/arrival_model.hpp"
#include "world/online_assembly.hpp"

#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <map>
#include <string>

namespace swarmbuild::bench {
namespace {

const ShapeMap& shape(const std::string& name) {
  static std::map<std::string, ShapeMap> cache;
  auto it = cache.find(name);
  if (it == cache.end()) it = cache.emplace(name, loadShape(name)).first;
  return it->second;
}

double peakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// One whole on-line assembly (S = 40, N = 4, quickest, experimental rates), the paper's run,
// with the paper's site choice (no joint safety), as the literal baseline does.
void onlineAssembly(benchmark::State& st, const std::string& name, int threads) {
  const ShapeMap& target = shape(name);
  const AttachmentRates rates = AttachmentRates::experimental();
  for (auto _ : st) {
    GillespieArrivals arrivals;
    SamplingPlanner planner({40, 4, SiteHeuristic::kQuickest, threads, SiteSafety::kNone}, rates);
    OnlineAssembly assembly(AssemblyState(target), std::move(planner), rates, arrivals, 1);
    const AssemblyRun run = assembly.run();
    benchmark::DoNotOptimize(run.totalTime);
    if (!run.complete) st.SkipWithError("incomplete assembly");
  }
  st.counters["cubes"] = static_cast<double>(target.size());
  st.counters["threads"] = threads;
}

void literalAssembly(benchmark::State& st, const std::string& name) {
  const ShapeMap& target = shape(name);
  LiteralRun run;
  for (auto _ : st) {
    run = runLiteralAssembly(target, 40, 4, AttachmentRates::experimental(), 1);
    benchmark::DoNotOptimize(run.totalTime);
    if (run.stuck) st.SkipWithError("literal run got stuck");
  }
  st.counters["cubes"] = static_cast<double>(target.size());
  st.counters["ns_per_removal"] =
      benchmark::Counter(static_cast<double>(run.removals) * static_cast<double>(st.iterations()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["draws_per_removal"] =
      static_cast<double>(run.draws) / static_cast<double>(run.removals);
}

void literalSampling(benchmark::State& st, const std::string& name) {
  const ShapeMap& target = shape(name);
  LiteralRun total;
  uint64_t seed = 0;
  for (auto _ : st) {
    const LiteralRun run = runLiteralSample(target, AttachmentRates::experimental(), seed++);
    total.removals += run.removals;
    total.draws += run.draws;
  }
  st.counters["cubes"] = static_cast<double>(target.size());
  st.counters["ns_per_removal"] =
      benchmark::Counter(static_cast<double>(total.removals),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["samples_per_s"] =
      benchmark::Counter(static_cast<double>(st.iterations()), benchmark::Counter::kIsRate);
}

// Sampling throughput: Algorithm 1 from the empty state, one thread, in batches as the planner
// hands them to a worker.
void sampling(benchmark::State& st, const std::string& name) {
  const ShapeMap& target = shape(name);
  const AssemblyState state(target);
  const StageSnapshot snapshot(state);
  SequenceGenerator generator(snapshot);
  const AttachmentRates rates = AttachmentRates::experimental();
  constexpr std::size_t kBatch = SequenceGenerator::kBatch;
  std::vector<Rng> rngs(kBatch, Rng(0));
  std::vector<SequenceSample> out(kBatch);
  uint64_t j = 0;
  for (auto _ : st) {
    for (Rng& rng : rngs) rng = Rng(deriveSeed(7, j++));
    generator.sampleBatch(rngs, rates, out);
    benchmark::DoNotOptimize(out.data());
  }
  st.counters["cubes"] = static_cast<double>(target.size());
  st.counters["ns_per_removal"] =
      benchmark::Counter(static_cast<double>(generator.removals()),
                         benchmark::Counter::kIsRate | benchmark::Counter::kInvert);
  st.counters["samples_per_s"] = benchmark::Counter(static_cast<double>(st.iterations() * kBatch),
                                                    benchmark::Counter::kIsRate);
  st.counters["searched_per_removal"] =
      static_cast<double>(generator.searchedCells()) / static_cast<double>(generator.removals());
}

// Planner latency: one stage (S = 40) from a half-built state, both cores.
void stageLatency(benchmark::State& st, const std::string& name, int threads) {
  const ShapeMap& target = shape(name);
  const auto order = findCompletion(AssemblyState(target), 3, 1);
  if (!order) {
    st.SkipWithError("no sequence");
    return;
  }
  const std::vector<Cell> half(order->begin(),
                               order->begin() + static_cast<long>(order->size() / 2));
  const AssemblyState state(target, half);
  SamplingPlanner planner({40, 4, SiteHeuristic::kQuickest, threads, SiteSafety::kNone},
                          AttachmentRates::experimental());
  uint64_t stage = 0;
  for (auto _ : st) {
    const StagePlan plan = planner.plan(state, deriveSeed(11, stage++));
    benchmark::DoNotOptimize(plan.sites.data());
  }
  st.counters["cubes"] = static_cast<double>(target.size());
  st.counters["remaining"] = static_cast<double>(state.remainingCount());
  st.counters["threads"] = planner.threads();
  st.counters["peak_rss_mib"] = peakRssMiB();
}

}  // namespace
}  // namespace swarmbuild::bench

using swarmbuild::bench::literalAssembly;
using swarmbuild::bench::literalSampling;
using swarmbuild::bench::onlineAssembly;
using swarmbuild::bench::sampling;
using swarmbuild::bench::stageLatency;

BENCHMARK_CAPTURE(literalAssembly, hand, std::string("hand"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(onlineAssembly, hand_threads1, std::string("hand"), 1)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(onlineAssembly, hand_threads2, std::string("hand"), 2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(2.0);
BENCHMARK_CAPTURE(literalSampling, hand, std::string("hand"))->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(literalSampling, pyramid_2300, std::string("pyramid"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(literalSampling, sponge_8000, std::string("sponge:3"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(literalSampling, pyramid_85320, std::string("pyramid:79"))
    ->Unit(benchmark::kSecond)
    ->Iterations(1);
BENCHMARK_CAPTURE(sampling, hand, std::string("hand"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sampling, pyramid_2300, std::string("pyramid"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sampling, sponge_8000, std::string("sponge:3"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(sampling, pyramid_85320, std::string("pyramid:79"))
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(sampling, eiffel, std::string("eiffel"))->Unit(benchmark::kMicrosecond);
BENCHMARK_CAPTURE(stageLatency, pyramid_85320_threads2, std::string("pyramid:79"), 2)
    ->Unit(benchmark::kMillisecond)
    ->MinTime(3.0);

BENCHMARK_MAIN();
