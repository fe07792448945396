#include "planner/sampling_planner.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"
#include "planner/worker_pool.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <map>
#include <optional>
#include <thread>

namespace swarmbuild {
namespace {}  // namespace

std::string_view toString(SiteHeuristic h) {
  switch (h) {
    case SiteHeuristic::kQuickest:
      return "quickest";
    case SiteHeuristic::kMost:
      return "most";
    case SiteHeuristic::kRandom:
      return "random";
  }
  return "unknown";
}

SiteHeuristic parseSiteHeuristic(std::string_view text) {
  if (text == "quickest") return SiteHeuristic::kQuickest;
  if (text == "most") return SiteHeuristic::kMost;
  if (text == "random") return SiteHeuristic::kRandom;
  throw Error(fmt::format(
      "--heuristic \"{}\": unknown heuristic; expected quickest, most or random", text));
}

// One generator per thread, kept across stages so that their buffers are reused.
struct SamplingPlanner::Workspace {
  explicit Workspace(int threads) : pool(threads), generators(static_cast<std::size_t>(threads)) {}
  WorkerPool pool;
  std::vector<std::unique_ptr<SequenceGenerator>> generators;
  uint64_t samples = 0;  // drawn so far
};

SamplingPlanner::SamplingPlanner(PlannerConfig config, AttachmentRates rates)
    : config_(config), rates_(std::move(rates)) {
  config_.validate();
  int threads = config_.threads;
  if (threads == 0) threads = allowedCpus();
  threads = std::min(threads, config_.samples);
  workspace_ = std::make_unique<Workspace>(threads);
}

SamplingPlanner::~SamplingPlanner() = default;
SamplingPlanner::SamplingPlanner(SamplingPlanner&&) noexcept = default;
SamplingPlanner& SamplingPlanner::operator=(SamplingPlanner&&) noexcept = default;

int SamplingPlanner::threads() const { return workspace_->pool.threads(); }

PlannerStatistics SamplingPlanner::statistics() const {
  PlannerStatistics total;
  total.samples = workspace_->samples;
  for (const auto& g : workspace_->generators) {
    if (!g) continue;
    total.removals += g->removals();
    total.searchedCells += g->searchedCells();
  }
  return total;
}

namespace {

// Runs of Algorithm 1 that look for a completion with every site filled (condition 5).
constexpr int kCertifyAttempts = 4;

// The heuristic's order, passing over the candidates that would break joint safety, then
// withdrawing the last chosen until a completion with all of them filled is found. A single
// new site on top of the outstanding ones needs no search: the sample that found it is the
// completion.
std::vector<Candidate> chooseJointlySafe(const AssemblyState& state,
                                         const std::vector<Cell>& outstanding,
                                         const std::vector<Candidate>& ranked, std::size_t n,
                                         uint64_t stageSeed, SequenceGenerator& generator,
                                         StagePlan& out) {
  JointSiteSet set(state, outstanding);
  std::vector<Candidate> chosen;
  for (const Candidate& c : ranked) {
    if (chosen.size() == n) break;
    if (set.tryAdd(c.cell)) {
      ++out.unsafeCandidates;
      continue;
    }
    chosen.push_back(c);
  }
  while (chosen.size() > 1 && !findCompletion(set.worstCase(), deriveSeed(stageSeed, "certify"),
                                              kCertifyAttempts, generator)) {
    set.removeLast();
    chosen.pop_back();
    ++out.withdrawnSites;
  }
  return chosen;
}

}  // namespace

StagePlan SamplingPlanner::plan(const AssemblyState& state, uint64_t stageSeed,
                                const std::vector<Cell>& outstanding,
                                const std::vector<Cell>& blocked) const {
  const bool joint = config_.siteSafety == SiteSafety::kJoint;
  StagePlan out;
  out.samples = config_.samples;
  if (state.complete()) {
    out.status = PlanStatus::kComplete;
    return out;
  }
  // Jointly safe sites are planned from the worst case: every outstanding site filled.
  std::optional<AssemblyState> worstCase;
  if (joint && !outstanding.empty()) {
    worstCase.emplace(state.withFilled(outstanding));
    out.outstanding = static_cast<int>(outstanding.size());
  }
  const AssemblyState& from = worstCase ? *worstCase : state;
  if (from.complete()) return out;  // every cube left is an outstanding site: nothing new

  const StageSnapshot snapshot(from);
  Workspace& ws = *workspace_;
  for (auto& g : ws.generators) {
    if (!g) {
      g = std::make_unique<SequenceGenerator>(snapshot);
    } else {
      g->reset(snapshot);
    }
  }
  // Sample j draws from its own stream, so batches of any size give the same samples; batches
  // are made small enough that every worker gets one.
  const int count = config_.samples;
  const int batch = std::clamp(count / ws.pool.threads(), 1, SequenceGenerator::kBatch);
  std::vector<SequenceSample> samples(static_cast<std::size_t>(count));
  ws.pool.run((count + batch - 1) / batch, [&](int worker, int task) {
    const int first = task * batch;
    const auto n = static_cast<std::size_t>(std::min(batch, count - first));
    static_assert(SequenceGenerator::kBatch == 2);
    const auto j = static_cast<uint64_t>(first);
    std::array<Rng, 2> rngs = {Rng(deriveSeed(stageSeed, j)), Rng(deriveSeed(stageSeed, j + 1))};
    ws.generators[static_cast<std::size_t>(worker)]->sampleBatch(
        std::span(rngs.data(), n), rates_, std::span(samples.data() + first, n));
  });
  ws.samples += static_cast<uint64_t>(config_.samples);

  // Keyed by cell so that the candidates come out in cell order, whatever the sample order.
  std::map<Cell, Candidate> found;
  for (const SequenceSample& s : samples) {
    if (s.status != PlanStatus::kOk) {
      ++out.failedSamples;
      continue;
    }
    Candidate& c = found[s.first];
    c.cell = s.first;
    c.configuration = s.firstConfiguration;
    ++c.count;
    c.totalCost += s.cost;
    c.totalCostSquared += s.cost * s.cost;
  }
  if (found.empty()) {
    out.status = PlanStatus::kStuck;
    return out;
  }
  for (auto& [cell, c] : found) out.candidates.push_back(c);

  std::vector<Candidate> ranked = out.candidates;
  // Blocked cells are no sites: they leave the ranking, and the first n of the rest are chosen.
  std::erase_if(ranked, [&](const Candidate& c) {
    return std::find(blocked.begin(), blocked.end(), c.cell) != blocked.end();
  });
  const std::size_t n =
      std::min<std::size_t>(static_cast<std::size_t>(config_.sites), ranked.size());
  switch (config_.heuristic) {
    case SiteHeuristic::kQuickest:
      std::stable_sort(ranked.begin(), ranked.end(), [](const Candidate& a, const Candidate& b) {
        if (a.meanCost() != b.meanCost()) return a.meanCost() < b.meanCost();
        return a.count > b.count;
      });
      break;
    case SiteHeuristic::kMost:
      std::stable_sort(ranked.begin(), ranked.end(), [](const Candidate& a, const Candidate& b) {
        if (a.count != b.count) return a.count > b.count;
        return a.meanCost() < b.meanCost();
      });
      break;
    case SiteHeuristic::kRandom: {
      // A partial Fisher-Yates shuffle: the first m are a uniform random subset, in draw order.
      // Joint safety may pass over some, so it shuffles all; the first n draws are the same.
      Rng rng(deriveSeed(stageSeed, "sites"));
      const std::size_t m = joint ? ranked.size() : n;
      for (std::size_t i = 0; i < m; ++i) {
        std::swap(ranked[i], ranked[i + rng.uniformBelow(ranked.size() - i)]);
      }
      break;
    }
  }
  if (!joint) {
    ranked.resize(n);
    out.sites = std::move(ranked);
  } else {
    out.sites = chooseJointlySafe(state, outstanding, ranked, n, stageSeed, *ws.generators[0], out);
  }

  // The within-site variance pooled over every candidate with two or more samples.
  double pooledSquares = 0;
  int pooledDegrees = 0;
  for (const Candidate& c : out.candidates) {
    if (c.count < 2) continue;
    pooledSquares += c.totalCostSquared - c.totalCost * c.meanCost();
    pooledDegrees += c.count - 1;
  }
  const double pooledVariance =
      pooledDegrees > 0 ? std::max(0.0, pooledSquares / pooledDegrees) : 0;
  std::vector<SiteCostStats> stats;
  for (const Candidate& c : out.sites) {
    const double variance =
        c.count >= 2
            ? std::max(0.0, (c.totalCostSquared - c.totalCost * c.meanCost()) / (c.count - 1))
            : 0;
    stats.push_back({c.count, c.meanCost(), variance});
  }
  out.estimate = estimateTimeRemaining(stats, state.remainingCount(), pooledVariance);
  return out;
}

std::optional<std::vector<Cell>> findCompletion(const AssemblyState& state, uint64_t seed,
                                                int attempts) {
  SequenceGenerator generator(state.layout());
  return findCompletion(state, seed, attempts, generator);
}

std::optional<std::vector<Cell>> findCompletion(const AssemblyState& state, uint64_t seed,
                                                int attempts, SequenceGenerator& generator) {
  if (state.complete()) return std::vector<Cell>{};
  const StageSnapshot snapshot(state);
  generator.reset(snapshot);
  const AttachmentRates unit{"unit", {1, 1, 1}};
  for (int j = 0; j < attempts; ++j) {
    Rng rng(deriveSeed(seed, static_cast<uint64_t>(j)));
    SequenceSample s = generator.sample(rng, unit, /*recordOrder=*/true);
    if (s.status == PlanStatus::kOk) return std::move(s.order);
  }
  return std::nullopt;
}

}  // namespace swarmbuild
