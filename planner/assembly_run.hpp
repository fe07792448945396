#pragma once

// The records of an on-line assembly, whoever runs it (OnlineAssembly, a PlannerNode, a
// replay): its placements, stages and changes, the target change rule and the stage seeds.
#include "maps/shape_map.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/calibrated_estimate.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"

#include <array>
#include <cstddef>
#include <cstdint>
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
  CalibratedEstimate calibrated;  ///< docs/estimator.md; invalid when switched off.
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
  int calibratedStages = 0;      ///< Stages with a valid calibrated estimate.
  double calibrated = 0;         ///< Fraction whose truth is inside [calibrated low, high].
  double calibratedMeanRelativeError = 0;  ///< Mean of |calibrated expected - truth| / truth.
};

/// Coverage of a complete run's estimates (all zero for an incomplete run).
EstimateCoverage measureCoverage(const AssemblyRun& run);

/// The planner seed of stage `stage` of a run with master seed `seed`:
/// deriveSeed(deriveSeed(seed, "stage"), stage). Every planner of a run (OnlineAssembly,
/// PlannerNode, a replay) uses it, so that each stage can be reproduced from a log.
uint64_t stageSeed(uint64_t seed, int64_t stage);

/// Runs of Algorithm 1 tried before a new target is refused as unreachable from what is built.
inline constexpr int kRetargetAttempts = 64;

/// An on-line target change (DESIGN.md section 2): `target` replaces the target of `state`
/// unless it is not admissible, a built cube is not part of it, or kRetargetAttempts runs of
/// Algorithm 1 from the built cubes all get stuck (seeded with deriveSeed(deriveSeed(seed,
/// "retarget"), built cubes)). `state` changes only if the outcome is accepted. Deterministic.
ChangeOutcome applyTargetChange(AssemblyState& state, const ShapeMap& target, uint64_t seed,
                                SimTime now);

}  // namespace swarmbuild
