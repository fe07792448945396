#pragma once

#include "maps/shape_map.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/sampling_planner.hpp"
#include "world/arrival_model.hpp"
#include "world/sim_time.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

/// A change to apply between stages, once `atPlacement` cubes are placed (0: before the first).
struct ScheduledChange {
  std::size_t atPlacement = 0;
  std::optional<ShapeMap> target;        ///< A new target, if set.
  std::optional<AttachmentRates> rates;  ///< New true rates (the planner is told too), if set.
};

/// What became of a scheduled change.
struct ChangeOutcome {
  std::size_t atPlacement = 0;
  SimTime t = 0;
  std::string kind;  ///< "target" or "rates".
  std::string what;  ///< The new target's source or the rates' name.
  bool accepted = false;
  std::string reason;  ///< Why a target was refused.
};

/// One placement of a run.
struct PlacementRecord {
  int step = 0;   ///< 1-based.
  SimTime t = 0;  ///< When the cube arrived.
  Cell cell;
  int configuration = 0;  ///< k when it was placed.
  int stage = 0;          ///< The stage whose promoted sites it filled.
};

/// One stage of a run: the planner's view before an arrival.
struct StageRecord {
  int stage = 0;
  SimTime t = 0;
  std::size_t remaining = 0;
  int samples = 0;
  int failedSamples = 0;
  int sitesFound = 0;
  int sitesChosen = 0;
  TimeEstimate estimate;
};

/// A whole on-line assembly.
struct AssemblyRun {
  std::vector<PlacementRecord> placements;
  std::vector<StageRecord> stages;
  std::vector<ChangeOutcome> changes;
  bool complete = false;
  bool stuck = false;  ///< Stopped because the planner found no sequence (a dead state).
  SimTime totalTime = 0;
  std::array<int, 3> configurationCounts{};  ///< Placements with k = 1, 2, 3.
  std::string finalTarget;                   ///< Source of the target in force at the end.
  std::size_t finalTargetCubes = 0;
};

/// How often the truth fell inside the per-stage intervals (DESIGN.md: measured, not assumed).
struct EstimateCoverage {
  int stages = 0;     ///< Stages with a valid estimate.
  double normal = 0;  ///< Fraction whose true remaining time is inside [normalLow, High].
  double gamma = 0;   ///< The same for [gammaLow, gammaHigh].
  double meanRelativeError = 0;  ///< Mean of |expected - truth| / truth.
};

/// Coverage of a complete run's estimates (all zero for an incomplete run).
EstimateCoverage measureCoverage(const AssemblyRun& run);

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

  const AssemblyState& state() const { return state_; }

 private:
  void applyChanges(std::size_t placed, SimTime now, AssemblyRun& run);

  AssemblyState state_;
  SamplingPlanner planner_;
  AttachmentRates trueRates_;
  ArrivalModel* arrivals_;
  uint64_t seed_;
  std::vector<ScheduledChange> changes_;
};

}  // namespace swarmbuild
