#include "world/online_assembly.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace swarmbuild {

namespace {
// Runs of Algorithm 1 tried before a new target is refused as unreachable from what is built.
constexpr int kRetargetAttempts = 64;
}  // namespace

OnlineAssembly::OnlineAssembly(AssemblyState state, SamplingPlanner planner,
                               AttachmentRates trueRates, ArrivalModel& arrivals, uint64_t seed)
    : state_(std::move(state)),
      planner_(std::move(planner)),
      trueRates_(std::move(trueRates)),
      arrivals_(&arrivals),
      seed_(seed) {}

void OnlineAssembly::schedule(ScheduledChange change) {
  // Stable: equal placement counts keep the order they were added in.
  auto at = std::upper_bound(
      changes_.begin(), changes_.end(), change.atPlacement,
      [](std::size_t placed, const ScheduledChange& c) { return placed < c.atPlacement; });
  changes_.insert(at, std::move(change));
}

void OnlineAssembly::applyChanges(std::size_t placed, SimTime now, AssemblyRun& run) {
  while (!changes_.empty() && changes_.front().atPlacement <= placed) {
    ScheduledChange change = std::move(changes_.front());
    changes_.erase(changes_.begin());
    if (change.target) {
      ChangeOutcome outcome{placed, now, "target", change.target->source(), false, ""};
      try {
        AssemblyState next = state_;
        next.setTarget(*change.target);
        const uint64_t seed = deriveSeed(deriveSeed(seed_, "retarget"), placed);
        if (findCompletion(next, seed, kRetargetAttempts)) {
          state_ = std::move(next);
          outcome.accepted = true;
        } else {
          outcome.reason =
              fmt::format("no assembly sequence from the {} built cubes to {} in {} attempts",
                          placed, change.target->source(), kRetargetAttempts);
        }
      } catch (const Error& e) {
        outcome.reason = e.what();
      }
      run.changes.push_back(std::move(outcome));
    }
    if (change.rates) {
      trueRates_ = *change.rates;
      planner_.setRates(*change.rates);
      run.changes.push_back({placed, now, "rates", change.rates->name, true, ""});
    }
  }
}

AssemblyRun OnlineAssembly::run(const std::function<void(const AssemblyState&)>& onStage) {
  AssemblyRun run;
  Rng arrivalRng(deriveSeed(seed_, "arrivals"));
  const uint64_t stageSeeds = deriveSeed(seed_, "stage");
  SimTime now = 0;
  for (int stage = 0;; ++stage) {
    applyChanges(state_.assembled().size(), now, run);
    if (state_.complete()) {
      run.complete = true;
      break;
    }
    const StagePlan plan =
        planner_.plan(state_, deriveSeed(stageSeeds, static_cast<uint64_t>(stage)));
    StageRecord record{stage,
                       now,
                       state_.remainingCount(),
                       plan.samples,
                       plan.failedSamples,
                       static_cast<int>(plan.candidates.size()),
                       static_cast<int>(plan.sites.size()),
                       plan.estimate};
    run.stages.push_back(record);
    if (plan.status == PlanStatus::kStuck) {
      run.stuck = true;
      break;
    }
    const Arrival arrival = arrivals_->next(plan.sites, state_, trueRates_, arrivalRng);
    SWARMBUILD_DEMAND(arrival.site < plan.sites.size() && arrival.delay >= 0,
                      "arrival outside the promoted sites");
    now += fromSeconds(arrival.delay);
    const Cell cell = plan.sites[arrival.site].cell;
    const int k = state_.configuration(cell);
    state_.place(cell);
    ++run.configurationCounts[static_cast<std::size_t>(k - 1)];
    run.placements.push_back({static_cast<int>(state_.assembled().size()), now, cell, k, stage});
    if (onStage) onStage(state_);
  }
  run.totalTime = now;
  run.finalTarget = state_.target().source();
  run.finalTargetCubes = state_.target().size();
  return run;
}

EstimateCoverage measureCoverage(const AssemblyRun& run) {
  EstimateCoverage c;
  if (!run.complete) return c;
  int inNormal = 0, inGamma = 0;
  double relativeError = 0;
  for (const StageRecord& s : run.stages) {
    if (!s.estimate.valid) continue;
    const double truth = toSeconds(run.totalTime - s.t);
    if (truth <= 0) continue;
    ++c.stages;
    inNormal += (truth >= s.estimate.normalLow && truth <= s.estimate.normalHigh) ? 1 : 0;
    inGamma += (truth >= s.estimate.gammaLow && truth <= s.estimate.gammaHigh) ? 1 : 0;
    relativeError += std::abs(s.estimate.expected - truth) / truth;
  }
  if (c.stages > 0) {
    c.normal = static_cast<double>(inNormal) / c.stages;
    c.gamma = static_cast<double>(inGamma) / c.stages;
    c.meanRelativeError = relativeError / c.stages;
  }
  return c;
}

}  // namespace swarmbuild
