#include "world/tank/fluidic_assembly.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"
#include "world/bus/planner_node.hpp"
#include "world/tank/tank.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <memory>
#include <optional>
#include <utility>

namespace swarmbuild::tank {

namespace {

// The tank as a transport model. One event is pending at a time: the next capture. After each
// plan the sinks become the new sites, and the tank runs (ahead of the world's clock, which
// nothing else moves) to its first capture, which the world then deposits at its time.
class FluidicModel final : public TransportModel {
 public:
  FluidicModel(ConstructionWorld& world, PlannerNode& node, Tank& tank, const FluidicConfig& config,
               const std::function<void(SimTime, const Message&)>& onMessage)
      : world_(&world), node_(&node), tank_(&tank), config_(config), onMessage_(onMessage) {}

  void start() override {
    const AssemblyState& state = node_->state();
    send(WorldRecord{0, state.world()});
    PlannerStatus status = node_->status();
    status.state = NodeState::kStarting;
    send(status);
    send(TargetChange{0, TargetKind::kInForce, 0, state.target().source(), state.target().cells()});
    send(Census{0, "", state.assembled()});
    nextStage();
  }

  std::optional<StopReason> stopReason() override {
    if (world_->physical().complete()) return StopReason::kComplete;
    if (node_->dead()) return StopReason::kPlannerDead;
    // At the limit's own event, so that the run's total time is the limit.
    if (timedOut_ && world_->now() >= timeoutAt_) return StopReason::kTimeLimit;
    return std::nullopt;
  }

  void finish() override {
    send(node_->status());
    FluidicRun& run = record();
    run.counters = node_->counters();
    run.physicsSteps = tank_->substepsTaken();
    run.flowFactorisations = tank_->flow().factorisations();
  }

 private:
  FluidicRun& record() { return static_cast<FluidicRun&>(world_->record()); }

  void send(const Message& message) {
    if (onMessage_) onMessage_(node_->now(), message);
  }

  // The next site set, its sinks, and the tank run to the capture it makes (or to the limit).
  void nextStage() {
    if (node_->state().complete()) return;
    const SiteSet sites = node_->plan();
    ++record().plans;
    send(sites);
    if (node_->dead()) return;
    std::vector<Cell> cells;
    cells.reserve(sites.sites.size());
    for (const Candidate& c : sites.sites) cells.push_back(c.cell);
    // A sink that stays open keeps its opening time; the others open now.
    std::vector<std::pair<Cell, SimTime>> opened;
    for (const Cell& c : cells) {
      const auto was = std::find_if(openedAt_.begin(), openedAt_.end(),
                                    [&](const auto& o) { return o.first == c; });
      opened.emplace_back(c, was == openedAt_.end() ? tank_->now() : was->second);
    }
    openedAt_ = std::move(opened);
    tank_->setSinks(cells);
    const SimTime from = tank_->now();
    const std::optional<CaptureEvent> capture =
        tank_->advanceToCapture(fromSeconds(config_.maxSeconds));
    // Exposure of every sink of the set, by its configuration, until the capture (or limit).
    const SimTime to = tank_->now();
    for (const Candidate& c : sites.sites) {
      record().attraction[static_cast<std::size_t>(c.configuration - 1)].exposure +=
          toSeconds(to - from);
    }
    if (!capture) {
      timedOut_ = true;
      timeoutAt_ = to;
      world_->queue().at(to, [] {});  // the limit, where the run stops
      return;
    }
    const auto site = std::find_if(sites.sites.begin(), sites.sites.end(),
                                   [&](const Candidate& c) { return c.cell == capture->cell; });
    FluidicCapture fc;
    fc.t = capture->t;
    fc.cell = capture->cell;
    fc.module = capture->module;
    fc.siteEpoch = sites.epoch;
    fc.sinksOpen = static_cast<int>(cells.size());
    const auto opened_at = std::find_if(openedAt_.begin(), openedAt_.end(),
                                        [&](const auto& o) { return o.first == capture->cell; });
    fc.openFor = opened_at == openedAt_.end() ? 0.0 : toSeconds(capture->t - opened_at->second);
    if (site == sites.sites.end()) {
      ++record().capturesOffSite;
    } else {
      fc.configuration = site->configuration;
      ++record().attraction[static_cast<std::size_t>(site->configuration - 1)].events;
    }
    std::erase_if(openedAt_, [&](const auto& o) { return o.first == capture->cell; });
    const int64_t epoch = sites.epoch;
    world_->queue().at(capture->t, [this, fc, epoch] { arrive(fc, epoch); });
  }

  void arrive(const FluidicCapture& capture, int64_t epoch) {
    // The module is there whatever the rules say: a refused capture is counted, and the
    // planner node is told the truth all the same.
    if (!world_->deposit(capture.cell, capture.module, epoch)) ++record().illegalCaptures;
    record().captures.push_back(capture);
    const PlacementReport report{world_->now(), kReporter, ++reports_, capture.cell, epoch};
    send(report);
    node_->onPlacement(report);
    nextStage();
  }

  static constexpr const char* kReporter = "tank";

  ConstructionWorld* world_;
  PlannerNode* node_;
  Tank* tank_;
  FluidicConfig config_;
  const std::function<void(SimTime, const Message&)>& onMessage_;
  std::vector<std::pair<Cell, SimTime>> openedAt_;
  int64_t reports_ = 0;
  bool timedOut_ = false;
  SimTime timeoutAt_ = 0;
};

// The work area: the target's bounding box in the plane.
WorkArea areaOf(const ShapeMap& target) {
  const auto& box = target.bounds();
  return {Cell{box.min().x(), box.min().y(), 0}, Cell{box.max().x(), box.max().y(), 0}};
}

// The tank of a run: round the target, the built cubes in it, the modules scattered.
std::unique_ptr<Tank> makeTank(const AssemblyState& state, const FluidicConfig& config,
                               uint64_t seed) {
  config.validate();
  if (state.world() != LatticeWorld::kPlanar) {
    throw Error("fluidic: the tank builds in the planar world only (--world planar)");
  }
  auto tank =
      std::make_unique<Tank>(config.tank, areaOf(state.target()), deriveSeed(seed, "fluidic-tank"));
  for (const Cell& c : state.assembled()) tank->addCube(c);
  tank->scatterModules();
  return tank;
}

}  // namespace

void checkFluidicTank(const AssemblyState& state, const FluidicConfig& config, uint64_t seed) {
  makeTank(state, config, seed);
}

FluidicRun runFluidicAssembly(const AssemblyState& state, SamplingPlanner planner,
                              const FluidicConfig& config, uint64_t seed,
                              const std::function<void(SimTime, const Message&)>& onMessage,
                              const std::function<void(std::size_t)>& onProgress) {
  const std::unique_ptr<Tank> tank = makeTank(state, config, seed);
  FluidicRun run;
  ConstructionWorld world(state, seed, run, onProgress);
  PlannerNode node("fluidic", state, std::move(planner), seed);
  FluidicModel model(world, node, *tank, config, onMessage);
  world.run(model);
  run.history = node.history();
  return run;
}

}  // namespace swarmbuild::tank
