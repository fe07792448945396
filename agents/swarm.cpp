// The swarm's transport model (agents/swarm_internal.hpp): its setup, the event loop's hooks
// (start, stop, finish), the messages between the structure and the planner node, and the
// robots' lives (added, failed, rescued, logged). How robots move, work at sites and use the
// depots is in swarm_motion.cpp, swarm_sites.cpp and swarm_depots.cpp.
#include "agents/swarm.hpp"

#include "agents/swarm_internal.hpp"
#include "maps/error.hpp"
#include "world/bus/event_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <utility>

namespace swarmbuild {

int SwarmConfig::marginInForce() const {
  if (margin >= 0) return margin;
  // The margin gives the robots on the lattice room. The waiting controller keeps at most its
  // share of them out (docs/swarm.md), so more robots need no more room than kWaitingCrowd.
  const int crowd = controller == "waiting" ? std::min(robots, kWaitingCrowd) : robots;
  return std::max(3, static_cast<int>(std::ceil(std::sqrt(static_cast<double>(crowd)) / 2)));
}

int SwarmConfig::depotsInForce(std::size_t rimCells) const {
  if (depots > 0) return depots;
  return std::clamp(robots / 25, 4, std::max(1, static_cast<int>(rimCells / 3)));
}

namespace swarm_internal {

Swarm::Swarm(const AssemblyState& state, SamplingPlanner planner, const SwarmConfig& config,
             uint64_t seed, EventLogWriter* log, const std::function<void(std::size_t)>& onProgress,
             MessageBus* robotBus)
    : config_(config),
      seed_(seed),
      world_(state, seed, run_, onProgress),
      area_(WorkArea::around(state.target(),
                             WorkAreaConfig{config.marginInForce(), config.headroom})),
      space_(area_, state.assembled()),
      motion_(config.motion),
      caches_(deriveSeed(seed, "caches"),
              {config.leaseSeconds, config.cacheRadius, config.messageLoss, config.messageDelay}),
      touched_(space_, caches_),
      reportLink_(world_.queue(), {config.reportLoss, config.reportDelay, 0},
                  Rng(deriveSeed(seed, "links"))),
      reports_(world_.queue(), reportLink_, fromSeconds(config.retrySeconds),
               [this](const ReportSender::Handle& pending) {
                 bus_.publish(Message{pending->report});
                 processBus();
               }),
      population_(
          world_.queue(), {config.robotFailureRate, config.replaceAfterSeconds},
          [this](int id) { onFailure(id); }, [this] { addRobot(); }),
      bus_("memq://"),
      node_("planner", state, std::move(planner), deriveSeed(seed, "planner")),
      service_(node_, bus_, log),
      stalls_(world_.queue(), bus_, config.rescueAfterSeconds,
              [this] {
                processBus();
                followTarget();
              }),
      log_(log),
      robotLog_(log, robotBus, config.motion) {
  node_.setLease(fromSeconds(config_.leaseSeconds));
  layOutDepots();
  // The smart substrate: every ground cell under the work area holds a cache.
  for (int x = area_.min().x; x <= area_.max().x; ++x) {
    for (int y = area_.min().y; y <= area_.max().y; ++y) caches_.addHolder({x, y, -1}, 0);
  }
  for (const Cell& c : state.assembled()) caches_.addHolder(c, 0);
  bus_.subscribe(channels::kSites, [this](const Delivery& d) {
    if (d.message) {
      caches_.publish(world_.now(), std::get<SiteSet>(*d.message), cacheMessages_,
                      cacheMessagesLost_);
      ++run_.plans;
      lastPublication_ = world_.now();
    }
  });
  bus_.subscribe(channels::kPlacementAck, [this](const Delivery& d) {
    if (d.message) onAck(std::get<PlacementAck>(*d.message));
  });
  for (int r = 0; r < config_.robots; ++r) addRobot();
}

SwarmRun Swarm::run() {
  world_.run(*this);
  return std::move(run_);
}

void Swarm::start() {
  service_.announceStart("");
  started_ = true;
  for (const Robot& r : robots_) {  // after the planner's start records
    robotLog_.added(r.id, world_.now(), depots_[static_cast<std::size_t>(r.depot)], false);
  }
  processBus();
  scheduleRepublish();
}

std::optional<StopReason> Swarm::stopReason() {
  // Complete once the planner knows it too: the last reports are still delivered, so that the
  // log ends with the whole run.
  if (world_.physical().complete() && node_.state().complete()) return StopReason::kComplete;
  if (node_.dead()) return StopReason::kPlannerDead;
  if (population_.extinct()) return StopReason::kNoRobotLeft;
  if (world_.nextEventAfter(fromSeconds(config_.maxSeconds))) return StopReason::kTimeLimit;
  if (world_.nextEventAfter(lastDeposit_ + fromSeconds(config_.noProgressSeconds))) {
    return stalledInTarget() > 0 ? StopReason::kBlockedByStalledRobots : StopReason::kNoProgress;
  }
  return std::nullopt;
}

void Swarm::finish() {
  service_.finish(std::string(toString(run_.stopReason)));
  for (Robot& r : robots_) {
    if (r.onLattice && population_.alive(r.id)) {
      r.record.busySeconds += toSeconds(world_.now() - r.enteredAt);
    }
    r.record.failedAt = population_.failedAt(r.id);
    run_.robots.push_back(r.record);
  }
  run_.messagesSent = cacheMessages_ + reportLink_.sent();
  run_.messagesLost = cacheMessagesLost_ + reportLink_.lost();
  run_.counters = node_.counters();
  run_.unbuildableCells = node_.unbuildable();
  run_.robotsRescued = stalls_.rescued();
  run_.depots = static_cast<int>(depots_.size());
  for (const Cell& door : depots_) {
    const bool held = std::any_of(robots_.begin(), robots_.end(), [&](const Robot& r) {
      return deadOnLattice(r) && r.cell == door;
    });
    if (held) ++run_.depotDoorsHeld;
  }
}

bool Swarm::deadOnLattice(const Robot& r) const { return !population_.alive(r.id) && r.onLattice; }

int Swarm::stalledInTarget() const {
  int n = 0;
  for (const Robot& r : robots_) {
    if (deadOnLattice(r) && world_.physical().target().contains(r.cell) &&
        !world_.physical().isAssembled(r.cell)) {
      ++n;
    }
  }
  return n;
}

void Swarm::processBus() {
  node_.tick(world_.now());
  bus_.drain();
  if (config_.replanWindowSeconds > 0 && node_.needsPlan()) {
    // Joint site safety holds for any subset of the outstanding sites filled in any order, so
    // the reports that arrive in the window are safe together; one plan then answers them all.
    if (!replanScheduled_) {
      replanScheduled_ = true;
      world_.queue().after(fromSeconds(config_.replanWindowSeconds), [this] {
        replanScheduled_ = false;
        node_.tick(world_.now());
        bus_.drain();
        plan();
      });
    }
    bus_.drain();  // the acknowledgements reach their subscribers
    return;
  }
  plan();
}

void Swarm::plan() {
  const auto start = std::chrono::steady_clock::now();  // a figure only
  const bool planned = service_.update();
  if (planned) {
    run_.planMillis.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
  }
  bus_.drain();  // the new site set and the acknowledgements reach their subscribers
}

void Swarm::followTarget() {
  if (node_.targetVersion() == worldTargetVersion_) return;
  worldTargetVersion_ = node_.targetVersion();
  world_.retarget(node_.state().target());
}

void Swarm::onAck(const PlacementAck& ack) {
  const auto it = pending_.find(ack.reporter);
  if (it == pending_.end() || it->second->report.seq != ack.seq) return;
  reports_.acknowledge(it->second, [this, reporter = ack.reporter] { pending_.erase(reporter); });
}

void Swarm::scheduleRepublish() {
  world_.queue().after(fromSeconds(config_.republishSeconds), [this] {
    if (stopReason()) return;
    if (world_.now() - lastPublication_ >= fromSeconds(config_.republishSeconds)) {
      node_.tick(world_.now());
      node_.requestPlan();
      processBus();
    }
    scheduleRepublish();
  });
}

void Swarm::addRobot() {
  const int id = population_.add();
  Robot r;
  r.id = id;
  r.rng = Rng(deriveSeed(deriveSeed(seed_, "robot"), static_cast<uint64_t>(id)));
  r.depot = id % static_cast<int>(depots_.size());
  r.controller = makeController(config_.controller, controllerConfig());
  robots_.push_back(std::move(r));
  if (started_) {
    robotLog_.added(id, world_.now(), depots_[static_cast<std::size_t>(robots_.back().depot)],
                    true);
  }
  population_.scheduleFailure(id, robots_.back().rng);
  later(id, fromSeconds(config_.pickupSeconds), [this, id] { enter(id); });
}

void Swarm::later(int id, SimTime delay, std::function<void()> action) {
  const uint64_t token = robot(id).actions;
  world_.queue().after(delay, [this, id, token, action = std::move(action)] {
    if (population_.alive(id) && robot(id).actions == token) action();
  });
}

void Swarm::onFailure(int id) {
  Robot& r = robot(id);
  ++r.actions;
  r.mode = Mode::kFailed;
  if (r.onLattice && config_.failureMode == FailureMode::kStall) {
    // It stands where it died, an obstacle: its fault goes to the planner as a message.
    r.record.busySeconds += toSeconds(world_.now() - r.enteredAt);
    robotLog_.stopped(id, world_.now(), r.cell, RobotRoute::Reason::kFailed);
    logState(r, RobotMode::kFailed);
    stalls_.stalled(fmt::format("robot-{}", r.id), r.cell,
                    r.carrying ? "stall on the lattice, its cube lost" : "stall on the lattice",
                    [this, id] { carryOff(id); });
    if (!stalls_.rescues()) reopenDoor(r.cell);
    return;
  }
  if (log_) {
    // Robot faults go into the log too (a replay passes over them).
    log_->write(world_.now(),
                Message{FaultEvent{world_.now(), FaultKind::kRobotFailed,
                                   fmt::format("robot-{}", r.id), r.onLattice ? r.cell : Cell{},
                                   fmt::format("{}{}{}", toString(config_.failureMode),
                                               r.onLattice ? " on the lattice" : " in a depot",
                                               r.carrying ? ", its cube lost" : "")}});
  }
  if (r.onLattice) {
    robotLog_.stopped(id, world_.now(), r.cell, RobotRoute::Reason::kFailed);
    r.record.busySeconds += toSeconds(world_.now() - r.enteredAt);
    if (config_.failureMode == FailureMode::kVanish) {
      space_.setRobot(r.cell, false);
      r.onLattice = false;
    }
  }
  logState(r, r.onLattice ? RobotMode::kFailed : RobotMode::kGone);
}

void Swarm::logState(const Robot& r, RobotMode mode) {
  const Cell at = onLattice(mode) ? r.cell : depots_[static_cast<std::size_t>(r.depot)];
  const bool carrying = r.carrying || mode == RobotMode::kWaiting;  // loaded, about to leave
  robotLog_.state(r.id, world_.now(), mode, at, carrying, r.mode == Mode::kToSite ? r.site : Cell{},
                  r.siteEpoch, r.record.deposits);
}

void Swarm::carryOff(int id) {
  Robot& r = robot(id);
  space_.setRobot(r.cell, false);
  r.onLattice = false;
  logState(r, RobotMode::kGone);  // carried off the lattice
}

ControllerConfig Swarm::controllerConfig() const {
  ControllerConfig c;
  c.tripPatienceSeconds = config_.tripPatienceSeconds;
  c.avoidSeconds = config_.avoidSeconds;
  c.sitesPerDecision = config_.sitesPerDecision;
  c.robotsPerSite = config_.robotsPerSite;
  c.depotWaitSeconds = config_.depotWaitSeconds;
  return c;
}

void Swarm::recordPositions() {
  const int64_t n = static_cast<int64_t>(run_.placements.size());
  if (n <= 0 || (n & (n - 1)) != 0) return;
  for (const Robot& r : robots_) {
    run_.positionChecks.push_back({world_.now(), r.id, r.onLattice, r.cell});
  }
}

}  // namespace swarm_internal

SwarmRun runSwarm(const AssemblyState& state, SamplingPlanner planner, const SwarmConfig& config,
                  uint64_t seed, EventLogWriter* log,
                  const std::function<void(std::size_t)>& onProgress, MessageBus* robotBus) {
  config.validate();
  initOmplOnce(seed);
  swarm_internal::Swarm swarm(state, std::move(planner), config, seed, log, onProgress, robotBus);
  return swarm.run();
}

}  // namespace swarmbuild
