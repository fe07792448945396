#pragma once

#include "planner/assembly_run.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/arrival_model.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

/// The on-line loop of Algorithm 2: plan a stage, let the arrival model fill one promoted site,
/// re-plan, until the target is complete. Scheduled changes take effect between stages.
/// Randomness: stage j's planner seed is deriveSeed(seed, "stage") then j; arrivals draw from
/// deriveSeed(seed, "arrivals"); so the same seed and inputs give the same run.
class OnlineAssembly {
 public:
  OnlineAssembly(AssemblyState state, SamplingPlanner planner, AttachmentRates trueRates,
                 ArrivalModel& arrivals, uint64_t seed);

  /// Adds a change; changes at the same placement count apply in the order added.
  void schedule(ScheduledChange change);

  /// Runs to completion (or a dead state). `onStage`, if set, is called after each placement.
  AssemblyRun run(const std::function<void(const AssemblyState&)>& onStage = {});
  /// The same run, reported event by event to `observer`.
  AssemblyRun run(AssemblyObserver& observer);

  const AssemblyState& state() const { return state_; }

 private:
  void applyChanges(std::size_t placed, SimTime now, AssemblyRun& run, AssemblyObserver& observer);

  AssemblyState state_;
  SamplingPlanner planner_;
  AttachmentRates trueRates_;
  ArrivalModel* arrivals_;
  uint64_t seed_;
  std::vector<ScheduledChange> changes_;
};

}  // namespace swarmbuild
