#include "planner/sampling_planner.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <map>

namespace swarmbuild {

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

void PlannerConfig::validate() const {
  if (samples < 1) throw Error(fmt::format("--samples {}: expected at least 1 sample", samples));
  if (sites < 1) throw Error(fmt::format("--sites {}: expected at least 1 site", sites));
}

SamplingPlanner::SamplingPlanner(PlannerConfig config, AttachmentRates rates)
    : config_(config), rates_(std::move(rates)) {
  config_.validate();
}

StagePlan SamplingPlanner::plan(const AssemblyState& state, uint64_t stageSeed) const {
  StagePlan out;
  out.samples = config_.samples;
  if (state.complete()) {
    out.status = PlanStatus::kComplete;
    return out;
  }
  const StageSnapshot snapshot(state);
  SequenceGenerator generator(snapshot);
  // Keyed by cell so that the candidates come out in cell order, whatever the sample order.
  std::map<Cell, Candidate> found;
  for (int j = 0; j < config_.samples; ++j) {
    Rng rng(deriveSeed(stageSeed, static_cast<uint64_t>(j)));
    const SequenceSample s = generator.sample(rng, rates_);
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
      // A partial Fisher-Yates shuffle: the first n are a uniform random subset, in draw order.
      Rng rng(deriveSeed(stageSeed, "sites"));
      for (std::size_t i = 0; i < n; ++i) {
        std::swap(ranked[i], ranked[i + rng.uniformBelow(ranked.size() - i)]);
      }
      break;
    }
  }
  ranked.resize(n);
  out.sites = std::move(ranked);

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
  if (state.complete()) return std::vector<Cell>{};
  const StageSnapshot snapshot(state);
  SequenceGenerator generator(snapshot);
  const AttachmentRates unit{"unit", {1, 1, 1}};
  for (int j = 0; j < attempts; ++j) {
    Rng rng(deriveSeed(seed, static_cast<uint64_t>(j)));
    SequenceSample s = generator.sample(rng, unit, /*recordOrder=*/true);
    if (s.status == PlanStatus::kOk) return std::move(s.order);
  }
  return std::nullopt;
}

}  // namespace swarmbuild
