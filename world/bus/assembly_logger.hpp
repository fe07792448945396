#pragma once

#include "planner/assembly_run.hpp"
#include "world/bus/messages.hpp"
#include "world/bus/planner_node.hpp"

#include <exception>
#include <functional>
#include <memory>
#include <string>

namespace swarmbuild {

/// Turns an OnlineAssembly run into the messages a planner node and its reporter would have
/// exchanged, in order, for an event log (or a bus): the start records (PlannerService), the
/// site set of each stage, each placement as a report from "arrivals" (seq = 1, 2, ...), each
/// scheduled change as its request followed by a status, and a final status. A shadow
/// PlannerNode takes every message too and supplies the statuses, so the log reads exactly like
/// a planner node's: `swarmbuild replay --check` reproduces it. Deterministic: the same run
/// gives the same messages.
class AssemblyLogger final : public AssemblyObserver {
 public:
  /// Where each message goes, with its simulated time. May throw: the first exception is kept
  /// and rethrown by finish(); nothing more is sent after it.
  using Sink = std::function<void(SimTime, const Message&)>;

  /// `startCensusSource` names where the cubes built at the start came from ("" for none).
  AssemblyLogger(Sink sink, std::string startCensusSource);

  void onStart(const AssemblyState& state, const SamplingPlanner& planner, uint64_t seed) override;
  void onChange(const ScheduledChange& change, const ChangeOutcome& outcome,
                const AssemblyState& state) override;
  void onStage(const StageRecord& record, const StagePlan& plan, uint64_t stageSeed,
               const AssemblyState& state) override;
  void onPlacement(const PlacementRecord& record, const AssemblyState& state) override;
  void onFinish(const AssemblyRun& run, const AssemblyState& state) override;

  /// Rethrows the sink's first exception, if any.
  void finish() const;
  /// Messages sent so far.
  int64_t messages() const { return messages_; }

 private:
  void send(const Message& message);

  static constexpr const char* kReporter = "arrivals";

  Sink sink_;
  std::string startCensusSource_;
  std::unique_ptr<PlannerNode> shadow_;
  int64_t reports_ = 0;
  int64_t messages_ = 0;
  std::exception_ptr error_;
};

}  // namespace swarmbuild
