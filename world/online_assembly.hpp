#pragma once

#include "planner/assembly_run.hpp"
#include "planner/assembly_state.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/calibrated_estimate.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/arrival_model.hpp"
#include "world/bus/messages.hpp"
#include "world/transport_model.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

namespace swarmbuild {

/// What watches an on-line assembly as it happens. Called on the run's thread, in order.
struct AssemblyWatch {
  /// Every message the planner node and the arrivals exchange, with its simulated time: the
  /// run's event log (`swarmbuild replay --check` reproduces it). An exception it throws
  /// ends the run and reaches run()'s caller.
  std::function<void(SimTime, const Message&)> onMessage;
  /// The number of cubes assembled, after each placement.
  std::function<void(std::size_t)> onProgress;
  /// Where the cubes built at the start came from, for the start census ("" for none).
  std::string startCensusSource;
};

/// The on-line loop of Algorithm 2 with the paper's arrivals (section 5): a transport model
/// (world/transport_model.hpp) in which a planner node plans a stage, the arrival model fills
/// one promoted site, the cube is reported to the node (reporter "arrivals", seq 1, 2, ...),
/// and the node re-plans, until the target is complete or no sequence is left (a dead state).
/// Scheduled changes reach the node as messages between stages. The node is the one every
/// other transport model drives (PlannerNode, named "assemble", master seed = the run's), so
/// its messages are the run's log. Randomness: stage j's planner seed is stageSeed(seed, j);
/// arrivals draw from deriveSeed(seed, "arrivals"); the same seed and inputs give the same run.
class OnlineAssembly {
 public:
  OnlineAssembly(AssemblyState state, SamplingPlanner planner, AttachmentRates trueRates,
                 ArrivalModel& arrivals, uint64_t seed);

  /// The calibrated estimate its planner node records per stage (PlannerNode).
  void setCalibratedEstimate(CalibratedEstimateConfig config) { calibrated_ = config; }

  /// Adds a change; changes at the same placement count apply in the order added.
  void schedule(ScheduledChange change);

  /// Runs to completion (or a dead state), watched by `watch`. Once per OnlineAssembly.
  AssemblyRun run(const AssemblyWatch& watch = {});

  /// The state: at the start before run(), at the end after it.
  const AssemblyState& state() const { return state_; }
  /// The world's record of the last run (deposits, stop reason, dead-state checks).
  const TransportRun& transportRecord() const { return record_; }

 private:
  AssemblyState state_;
  SamplingPlanner planner_;
  AttachmentRates trueRates_;
  ArrivalModel* arrivals_;
  uint64_t seed_;
  std::vector<ScheduledChange> changes_;
  TransportRun record_;
  CalibratedEstimateConfig calibrated_;
};

}  // namespace swarmbuild
