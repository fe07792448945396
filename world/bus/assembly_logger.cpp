#include "world/bus/assembly_logger.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <utility>

namespace swarmbuild {

AssemblyLogger::AssemblyLogger(Sink sink, std::string startCensusSource)
    : sink_(std::move(sink)), startCensusSource_(std::move(startCensusSource)) {}

void AssemblyLogger::send(const Message& message) {
  if (error_) return;
  try {
    sink_(shadow_->now(), message);
    ++messages_;
  } catch (...) {
    error_ = std::current_exception();
  }
}

void AssemblyLogger::finish() const {
  if (error_) std::rethrow_exception(error_);
}

void AssemblyLogger::onStart(const AssemblyState& state, const SamplingPlanner& planner,
                             uint64_t seed) {
  // The shadow never samples: one thread is plenty.
  PlannerConfig config = planner.config();
  config.threads = 1;
  shadow_ = std::make_unique<PlannerNode>("assemble", state,
                                          SamplingPlanner(config, planner.rates()), seed);
  PlannerStatus status = shadow_->status();
  status.state = NodeState::kStarting;
  send(status);
  send(TargetChange{0, TargetKind::kInForce, 0, state.target().source(), state.target().cells()});
  send(Census{0, startCensusSource_, state.assembled()});
}

void AssemblyLogger::onChange(const ScheduledChange& change, const ChangeOutcome& outcome,
                              const AssemblyState& state) {
  if (outcome.kind == "target") {
    const TargetChange request{outcome.t, TargetKind::kRequest, -1, change.target->source(),
                               change.target->cells()};
    send(request);
    const std::optional<ChangeOutcome> shadow = shadow_->onTargetChange(request);
    SWARMBUILD_DEMAND(
        shadow && shadow->accepted == outcome.accepted,
        fmt::format("the log's planner and the run disagree on the target {}", outcome.what));
    if (outcome.accepted) {
      send(TargetChange{outcome.t, TargetKind::kInForce, shadow_->targetVersion(),
                        state.target().source(), state.target().cells()});
    }
  } else {
    const RateUpdate update{outcome.t, *change.rates};
    send(update);
    const ChangeOutcome shadow = shadow_->onRates(update);
    SWARMBUILD_DEMAND(shadow.accepted, "the log's planner refused rates the run accepted");
  }
  send(shadow_->status());
}

void AssemblyLogger::onStage(const StageRecord& record, const StagePlan& plan, uint64_t stageSeed,
                             const AssemblyState& state) {
  SWARMBUILD_DEMAND(record.t == shadow_->now(), "the log's planner clock left the run's");
  const SiteSet sites =
      toSiteSet(plan, record.stage, stageSeed, record.t, state, shadow_->targetVersion());
  shadow_->adopt(sites);
  send(sites);
}

void AssemblyLogger::onPlacement(const PlacementRecord& record, const AssemblyState&) {
  const PlacementReport report{record.t, kReporter, ++reports_, record.cell, record.stage};
  send(report);
  const ReportOutcome outcome = shadow_->onPlacement(report);
  SWARMBUILD_DEMAND(outcome == ReportOutcome::kApplied,
                    fmt::format("the log's planner found the placement at {} {}",
                                toString(record.cell), toString(outcome)));
}

void AssemblyLogger::onFinish(const AssemblyRun&, const AssemblyState&) { send(shadow_->status()); }

}  // namespace swarmbuild
