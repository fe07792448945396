#include "world/online_assembly.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>

namespace swarmbuild {

namespace {

// Adapts the progress callback of run() to an observer.
class PlacementCallback final : public AssemblyObserver {
 public:
  explicit PlacementCallback(const std::function<void(const AssemblyState&)>& f) : f_(&f) {}
  void onPlacement(const PlacementRecord&, const AssemblyState& state) override {
    if (*f_) (*f_)(state);
  }

 private:
  const std::function<void(const AssemblyState&)>* f_;
};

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

void OnlineAssembly::applyChanges(std::size_t placed, SimTime now, AssemblyRun& run,
                                  AssemblyObserver& observer) {
  while (!changes_.empty() && changes_.front().atPlacement <= placed) {
    ScheduledChange change = std::move(changes_.front());
    changes_.erase(changes_.begin());
    if (change.target) {
      run.changes.push_back(applyTargetChange(state_, *change.target, seed_, now));
      observer.onChange(change, run.changes.back(), state_);
    }
    if (change.rates) {
      trueRates_ = *change.rates;
      planner_.setRates(*change.rates);
      run.changes.push_back({placed, now, "rates", change.rates->name, true, ""});
      observer.onChange(change, run.changes.back(), state_);
    }
  }
}

AssemblyRun OnlineAssembly::run(const std::function<void(const AssemblyState&)>& onStage) {
  PlacementCallback observer(onStage);
  return run(observer);
}

AssemblyRun OnlineAssembly::run(AssemblyObserver& observer) {
  AssemblyRun run;
  Rng arrivalRng(deriveSeed(seed_, "arrivals"));
  SimTime now = 0;
  observer.onStart(state_, planner_, seed_);
  for (int stage = 0;; ++stage) {
    applyChanges(state_.assembled().size(), now, run, observer);
    if (state_.complete()) {
      run.complete = true;
      break;
    }
    const uint64_t seed = stageSeed(seed_, stage);
    const StagePlan plan = planner_.plan(state_, seed);
    StageRecord record{stage,
                       now,
                       state_.remainingCount(),
                       plan.samples,
                       plan.failedSamples,
                       static_cast<int>(plan.candidates.size()),
                       static_cast<int>(plan.sites.size()),
                       plan.estimate};
    run.stages.push_back(record);
    observer.onStage(record, plan, seed, state_);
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
    observer.onPlacement(run.placements.back(), state_);
  }
  run.totalTime = now;
  run.finalTarget = state_.target().source();
  run.finalTargetCubes = state_.target().size();
  observer.onFinish(run, state_);
  return run;
}

}  // namespace swarmbuild
