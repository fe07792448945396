#include "world/online_assembly.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"
#include "world/bus/planner_node.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <optional>
#include <utility>

namespace swarmbuild {

namespace {

// The paper's process as a transport model. One event is pending at a time: the next arrival.
// Each arrival is deposited, reported to the node, the changes due are sent to it, and the
// node plans the next stage, whose sites the arrival model draws the next arrival from.
class GillespieModel final : public TransportModel {
 public:
  GillespieModel(ConstructionWorld& world, PlannerNode& node, AttachmentRates trueRates,
                 ArrivalModel& arrivals, std::vector<ScheduledChange>& changes,
                 const AssemblyWatch& watch)
      : world_(&world),
        node_(&node),
        trueRates_(std::move(trueRates)),
        arrivals_(&arrivals),
        changes_(&changes),
        watch_(&watch),
        rng_(deriveSeed(world.seed(), "arrivals")) {}

  void start() override {
    const AssemblyState& state = node_->state();
    // Only a run outside the 3-D world says so, so that 3-D logs keep their bytes.
    if (state.world() != LatticeWorld::k3d) send(WorldRecord{0, state.world()});
    PlannerStatus status = node_->status();
    status.state = NodeState::kStarting;
    send(status);
    send(TargetChange{0, TargetKind::kInForce, 0, state.target().source(), state.target().cells()});
    send(Census{0, watch_->startCensusSource, state.assembled()});
    nextStage();
  }

  std::optional<StopReason> stopReason() override {
    if (world_->physical().complete()) return StopReason::kComplete;
    if (node_->dead()) return StopReason::kPlannerDead;
    return std::nullopt;
  }

  void finish() override {
    send(node_->status());
    world_->record().counters = node_->counters();
  }

 private:
  // The node's clock stamps every message, as a node's own log would.
  void send(const Message& message) {
    if (watch_->onMessage) watch_->onMessage(node_->now(), message);
  }

  void applyChanges() {
    const std::size_t placed = node_->state().assembled().size();
    while (!changes_->empty() && changes_->front().atPlacement <= placed) {
      const ScheduledChange change = std::move(changes_->front());
      changes_->erase(changes_->begin());
      if (change.target) {
        const TargetChange request{node_->now(), TargetKind::kRequest, -1, change.target->source(),
                                   change.target->cells()};
        send(request);
        const std::optional<ChangeOutcome> outcome = node_->onTargetChange(request);
        if (outcome && outcome->accepted) {
          const ShapeMap& target = node_->state().target();
          world_->retarget(target);
          send(TargetChange{node_->now(), TargetKind::kInForce, node_->targetVersion(),
                            target.source(), target.cells()});
        }
        send(node_->status());
      }
      if (change.rates) {
        const RateUpdate update{node_->now(), *change.rates};
        send(update);
        if (node_->onRates(update).accepted) trueRates_ = *change.rates;
        send(node_->status());
      }
    }
  }

  // Between two arrivals: the changes due, then (unless the run is over) the next stage's
  // site set and the arrival drawn among its sites.
  void nextStage() {
    applyChanges();
    if (node_->state().complete()) return;
    const SiteSet sites = node_->plan();
    ++world_->record().plans;
    send(sites);
    if (node_->dead()) return;
    const Arrival arrival = arrivals_->next(sites.sites, node_->state(), trueRates_, rng_);
    SWARMBUILD_DEMAND(arrival.site < sites.sites.size() && arrival.delay >= 0,
                      "arrival outside the promoted sites");
    const Cell cell = sites.sites[arrival.site].cell;
    const int64_t epoch = sites.epoch;
    world_->queue().at(node_->now() + fromSeconds(arrival.delay),
                       [this, cell, epoch] { arrive(cell, epoch); });
  }

  void arrive(Cell cell, int64_t epoch) {
    SWARMBUILD_DEMAND(world_->deposit(cell, 0, epoch),
                      fmt::format("the rules refused the promoted site {}", toString(cell)));
    const PlacementReport report{world_->now(), kReporter, ++reports_, cell, epoch};
    const ReportOutcome outcome = node_->onPlacement(report);
    SWARMBUILD_DEMAND(outcome == ReportOutcome::kApplied,
                      fmt::format("the planner node found the placement at {} {}", toString(cell),
                                  toString(outcome)));
    // Logged once the node has taken it, so that the node's clock, which stamps the log, is
    // that of the arrival (not of the stage before), as in the node's own log.
    send(report);
    nextStage();
  }

  static constexpr const char* kReporter = "arrivals";

  ConstructionWorld* world_;
  PlannerNode* node_;
  AttachmentRates trueRates_;
  ArrivalModel* arrivals_;
  std::vector<ScheduledChange>* changes_;
  const AssemblyWatch* watch_;
  Rng rng_;
  int64_t reports_ = 0;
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

AssemblyRun OnlineAssembly::run(const AssemblyWatch& watch) {
  record_ = {};
  ConstructionWorld world(state_, seed_, record_, watch.onProgress);
  PlannerNode node("assemble", state_, std::move(planner_), seed_);
  node.setCalibratedEstimate(calibrated_);
  GillespieModel model(world, node, trueRates_, *arrivals_, changes_, watch);
  world.run(model);
  state_ = node.state();
  return node.history();
}

}  // namespace swarmbuild
