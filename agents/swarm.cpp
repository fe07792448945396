#include "agents/swarm.hpp"

#include "agents/climbable_space.hpp"
#include "agents/depot_patch.hpp"
#include "agents/robot_controller.hpp"
#include "agents/robot_log.hpp"
#include "agents/stall_rescue.hpp"
#include "agents/structure_caches.hpp"
#include "maps/error.hpp"
#include "planner/random.hpp"
#include "world/async_assembly.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/planner_node.hpp"
#include "world/bus/planner_service.hpp"
#include "world/event_queue.hpp"
#include "world/lossy_link.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <map>
#include <memory>
#include <span>
#include <unordered_map>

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

namespace {

enum class Mode { kInDepot, kToSite, kExploring, kReturning, kFailed };

// A robot going home to its own depot looks this many times at a busy door before any depot will
// do.
constexpr int kHomeTries = 20;

struct Robot {
  int id = 0;
  Mode mode = Mode::kInDepot;
  bool onLattice = false;
  bool carrying = false;
  Cell cell;
  int depot = 0;
  Cell site;  // the site it heads for (kToSite)
  int64_t siteEpoch = -1;
  std::vector<Cell> route;
  std::size_t routePos = 0;
  double waited = 0;
  SimTime enteredAt = 0;
  std::unique_ptr<RobotController> controller;        // its behaviour
  uint64_t actions = 0;                               // invalidates scheduled steps after a failure
  int fruitless = 0;                                  // trips in a row abandoned with the cube
  int leftFrom = -1;                                  // the depot of its last departure
  DepotPatch::Mark mark = DepotPatch::Mark::kToSite;  // the kind of mark it left
  int homeTries = 0;                                  // looks at its own busy door on this way home
  Rng rng{0};
  SwarmRobotRecord record;
};

// The swarm as a transport model: robots that climb the structure along OMPL routes, caches
// in the structure, a lossy link for reports and acknowledgements, and the planner node in a
// PlannerService on an in-process LCM bus.
class Swarm final : public TransportModel {
 public:
  Swarm(const AssemblyState& state, SamplingPlanner planner, const SwarmConfig& config,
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
    // Depots: evenly spaced along the rim.
    const std::vector<Cell> rim = area_.rimGroundCells();
    const int depots = config_.depotsInForce(rim.size());
    if (depots > static_cast<int>(rim.size())) {
      throw Error(
          fmt::format("--depots {}: the work area's rim has only {} cells", depots, rim.size()));
    }
    for (int d = 0; d < depots; ++d) {
      depots_.push_back(
          rim[rim.size() * static_cast<std::size_t>(d) / static_cast<std::size_t>(depots)]);
      patches_.emplace_back(depots_.back(), depots, fromSeconds(config_.markLifeSeconds));
    }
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

  SwarmRun run() {
    world_.run(*this);
    return std::move(run_);
  }

  void start() override {
    service_.announceStart("");
    started_ = true;
    for (const Robot& r : robots_) {  // after the planner's start records
      robotLog_.added(r.id, world_.now(), depots_[static_cast<std::size_t>(r.depot)], false);
    }
    processBus();
    scheduleRepublish();
  }

  std::optional<StopReason> stopReason() override {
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

  void finish() override {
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
  }

 private:
  // Stalled robots standing in unfilled target cells: those cells can never be filled.
  int stalledInTarget() const {
    int n = 0;
    for (const Robot& r : robots_) {
      if (!population_.alive(r.id) && r.onLattice && world_.physical().target().contains(r.cell) &&
          !world_.physical().isAssembled(r.cell)) {
        ++n;
      }
    }
    return n;
  }

  SimTime exponential(Rng& rng, double meanSeconds) {
    return meanSeconds > 0 ? fromSeconds(rng.exponential(1.0 / meanSeconds)) : 0;
  }

  // --- Messages between the structure and the planner (over LCM, delayed and lossy). ---

  void processBus() {
    node_.tick(world_.now());
    bus_.drain();
    const auto start = std::chrono::steady_clock::now();  // a figure only
    const bool planned = service_.update();
    if (planned) {
      run_.planMillis.push_back(
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
              .count());
    }
    bus_.drain();  // the new site set and the acknowledgements reach their subscribers
  }

  // The planner gave cells up (a robot stays in one for good): the world's target follows, so
  // that the run completes with the rest (the caches' sites there are refused as off-target).
  void followTarget() {
    if (node_.targetVersion() == worldTargetVersion_) return;
    worldTargetVersion_ = node_.targetVersion();
    world_.retarget(node_.state().target());
  }

  // The planner's answer to a report still pending goes back over the report link.
  void onAck(const PlacementAck& ack) {
    const auto it = pending_.find(ack.reporter);
    if (it == pending_.end() || it->second->report.seq != ack.seq) return;
    reports_.acknowledge(it->second, [this, reporter = ack.reporter] { pending_.erase(reporter); });
  }

  void scheduleRepublish() {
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

  // --- Robots. ---

  void addRobot() {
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

  Robot& robot(int id) { return robots_[static_cast<std::size_t>(id)]; }

  // Schedules an action of a robot that still holds when it comes (not failed since).
  void later(int id, SimTime delay, std::function<void()> action) {
    const uint64_t token = robot(id).actions;
    world_.queue().after(delay, [this, id, token, action = std::move(action)] {
      if (population_.alive(id) && robot(id).actions == token) action();
    });
  }

  // Robot `id` has just failed (RobotPopulation counted it): what it leaves behind.
  void onFailure(int id) {
    Robot& r = robot(id);
    ++r.actions;
    r.mode = Mode::kFailed;
    if (r.onLattice && config_.failureMode == FailureMode::kStall) {
      // It stands where it died, an obstacle: its fault goes to the planner as a message.
      r.record.busySeconds += toSeconds(world_.now() - r.enteredAt);
      stalls_.stalled(fmt::format("robot-{}", r.id), r.cell,
                      r.carrying ? "stall on the lattice, its cube lost" : "stall on the lattice",
                      [this, id] { carryOff(id); });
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

  // Its state in the robot log (sent when it changed).
  void logState(const Robot& r, RobotMode mode) {
    const Cell at = onLattice(mode) ? r.cell : depots_[static_cast<std::size_t>(r.depot)];
    const bool carrying = r.carrying || mode == RobotMode::kWaiting;  // loaded, about to leave
    robotLog_.state(r.id, world_.now(), mode, at, carrying,
                    r.mode == Mode::kToSite ? r.site : Cell{}, r.siteEpoch, r.record.deposits);
  }

  // A rescuer takes stalled robot `id` off the lattice (to a depot, where it stays dead).
  void carryOff(int id) {
    Robot& r = robot(id);
    space_.setRobot(r.cell, false);
    r.onLattice = false;
  }

  // Leaves the depot with a cube when its controller, reading the depot's patch, lets it go
  // and the exit cell is free.
  void enter(int id) {
    Robot& r = robot(id);
    DepotPatch& patch = patches_[static_cast<std::size_t>(r.depot)];
    if (const SimTime wait = r.controller->inDepot(patch.read(caches_, world_.now())); wait > 0) {
      ++r.record.depotWaits;
      ++run_.depotWaits;
      logState(r, RobotMode::kWaiting);
      later(id, wait, [this, id] { enter(id); });
      return;
    }
    const Cell exit = depots_[static_cast<std::size_t>(r.depot)];
    if (!space_.isFree(exit)) {
      logState(r, RobotMode::kWaiting);
      later(id, fromSeconds(config_.waitStepSeconds + r.rng.uniform01()),
            [this, id] { enter(id); });
      return;
    }
    space_.setRobot(exit, true);
    // Its mark says whether it leaves knowing a site or to look for one.
    r.mark = r.controller->remembersAny(world_.now()) ? DepotPatch::Mark::kToSite
                                                      : DepotPatch::Mark::kExploring;
    patch.markLeaving(world_.now(), r.mark);
    r.leftFrom = r.depot;
    r.homeTries = 0;
    r.onLattice = true;
    r.enteredAt = world_.now();
    r.cell = exit;
    if (!r.carrying) ++r.record.trips;  // a new cube (not one brought back)
    r.carrying = true;
    logState(r, RobotMode::kCarrying);
    r.controller->beginTrip(senses(r));
    run_.maxRobotsOnLattice = std::max(run_.maxRobotsOnLattice, space_.robotCount());
    touch(r);
    decide(id);
  }

  // The caches a robot touches: the cubes and ground cells among the 26 neighbours of its cell
  // (what makes the cell climbable, so there is always one).
  std::vector<Cell> touchedHolders(Cell c) const {
    std::vector<Cell> out;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell n{c.x + dx, c.y + dy, c.z + dz};
          if ((n.z == -1 || space_.hasCube(n)) && caches_.isHolder(n)) out.push_back(n);
        }
      }
    }
    return out;
  }

  RobotSenses senses(const Robot& r) const { return {world_.now(), r.cell, r.enteredAt}; }

  ControllerConfig controllerConfig() const {
    ControllerConfig c;
    c.tripPatienceSeconds = config_.tripPatienceSeconds;
    c.avoidSeconds = config_.avoidSeconds;
    c.sitesPerDecision = config_.sitesPerDecision;
    c.robotsPerSite = config_.robotsPerSite;
    c.depotWaitSeconds = config_.depotWaitSeconds;
    return c;
  }

  // The robot reads the caches it touches and tells its controller what they hold.
  void touch(Robot& r) {
    const SimTime now = world_.now();
    const SimTime lease = caches_.lease();
    // Neighbouring caches mostly hold the same set: read each distinct set once, keeping a
    // site if any cache holding that set is within its radius of it.
    std::vector<std::pair<const SiteSet*, std::vector<Cell>>> read;
    for (const Cell& h : touchedHolders(r.cell)) {
      const SiteSet* s = caches_.freshest(h, now);
      if (!s) continue;
      auto it = std::find_if(read.begin(), read.end(), [s](const auto& p) { return p.first == s; });
      if (it == read.end()) {
        read.emplace_back(s, std::vector<Cell>{h});
      } else {
        it->second.push_back(h);
      }
    }
    std::vector<SiteSighting> sightings;
    for (const auto& [s, holders] : read) {
      for (const Candidate& c : s->sites) {
        if (std::any_of(holders.begin(), holders.end(),
                        [&](Cell h) { return caches_.inRadius(h, c.cell); })) {
          sightings.push_back({c.cell, s->utime + lease});
        }
      }
    }
    r.controller->sense(senses(r), sightings,
                        [this](Cell c) { return world_.physical().isAssembled(c); });
  }

  // A site it could not use (filled, not promoted any more, blocked, no route): its controller
  // passes over it for a while, so the robot in the way moves on, and a cache may promote it
  // again.
  void giveUp(Robot& r, Cell site) {
    r.controller->giveUp(site, senses(r));
    ++r.record.giveUps;
  }

  // A carrying robot: its controller decides; the world carries it out.
  void decide(int id) {
    Robot& r = robot(id);
    const RobotDecision decision = r.controller->decide(senses(r));
    if (decision.intent == RobotDecision::Intent::kGoHome) {
      ++r.record.retreats;
      goHome(id);  // with the cube: it waits in the depot, then tries again
      return;
    }
    for (const Cell& site : decision.sites) {
      std::vector<Cell> stands;
      for (const Cell& d : kFaceOffsets) {
        const Cell s = site + d;
        if (space_.isFree(s, r.cell)) stands.push_back(s);
      }
      std::stable_sort(stands.begin(), stands.end(),
                       [&](Cell a, Cell b) { return manhattan(a, r.cell) < manhattan(b, r.cell); });
      if (!stands.empty() && travelTo(id, stands.front(), RobotRoute::Reason::kToSite, site)) {
        r.mode = Mode::kToSite;
        r.site = site;
        logState(r, RobotMode::kCarrying);
        return;
      }
      giveUp(r, site);
    }
    r.mode = Mode::kExploring;
    logState(r, RobotMode::kCarrying);
    explore(id);
  }

  // Plans a route with OMPL and starts along it. False if there is none.
  bool travelTo(int id, Cell goal, RobotRoute::Reason why, Cell site = {}) {
    Robot& r = robot(id);
    if (goal == r.cell) {
      r.route = {r.cell};
      r.routePos = 0;
      robotLog_.planned(id, world_.now(), r.route, why, r.carrying, site);
      later(id, 0, [this, id] { arrived(id); });
      return true;
    }
    const auto start = std::chrono::steady_clock::now();  // a figure only
    const MotionPlan plan = motion_.plan(space_, r.cell, goal, r.rng.next());
    run_.motionMillis.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    ++run_.motionPlans;
    if (plan.status != MotionStatus::kExact) {
      ++run_.motionFailures;
      if (plan.status == MotionStatus::kNotFound) ++run_.motionNotFound;
      return false;
    }
    r.route = plan.cells;
    r.routePos = 0;
    r.waited = 0;
    robotLog_.planned(id, world_.now(), r.route, why, r.carrying, site);
    later(id, 0, [this, id] { step(id); });
    return true;
  }

  void step(int id) {
    Robot& r = robot(id);
    if (r.routePos + 1 >= r.route.size()) {
      arrived(id);
      return;
    }
    const Cell next = r.route[r.routePos + 1];
    if (!space_.isFree(next)) {
      robotLog_.stopped(
          id, world_.now(), r.cell,
          space_.isClimbable(next) ? RobotRoute::Reason::kBlocked : RobotRoute::Reason::kReplan);
      if (!space_.isClimbable(next)) {
        // The structure changed under the route: plan again.
        ++r.record.replans;
        resume(id);
        return;
      }
      r.waited += config_.waitStepSeconds;  // another robot is in the way
      if (r.waited >= config_.patienceSeconds) {
        ++r.record.replans;
        r.waited = 0;
        wander(id, [this, id] { resume(id); });
        return;
      }
      later(id, fromSeconds(config_.waitStepSeconds), [this, id] { step(id); });
      return;
    }
    space_.setRobot(r.cell, false);
    space_.setRobot(next, true);
    const double seconds = stepSeconds(r.cell, next, config_.motion);
    const Cell from = r.cell;
    r.cell = next;
    r.record.distance += 1;
    ++r.routePos;
    robotLog_.moved(id, world_.now(), from, std::span<const Cell>(r.route).subspan(r.routePos),
                    r.carrying, RobotRoute::Reason::kResumed);
    touch(r);
    later(id, fromSeconds(seconds), [this, id] { step(id); });
  }

  // Picks up what the robot was doing after a blocked or changed route.
  void resume(int id) {
    Robot& r = robot(id);
    if (r.mode == Mode::kReturning) {
      goHome(id);
    } else {
      decide(id);
    }
  }

  void explore(int id) {
    Robot& r = robot(id);
    touch(r);
    if (r.controller->readyToDecide(senses(r))) {
      decide(id);
      return;
    }
    wander(id, [this, id] { explore(id); });
  }

  void arrived(int id) {
    Robot& r = robot(id);
    if (r.mode == Mode::kReturning) {
      space_.setRobot(r.cell, false);
      r.onLattice = false;
      r.record.busySeconds += toSeconds(world_.now() - r.enteredAt);
      r.mode = Mode::kInDepot;
      logState(r, r.carrying ? RobotMode::kBackingOff : RobotMode::kPickingUp);
      DepotPatch& patch = patches_[static_cast<std::size_t>(r.depot)];
      // Its mark is in the patch of the depot it left from; elsewhere it rubs out none.
      if (r.leftFrom == r.depot) patch.markReturn(world_.now(), r.mark);
      patch.writeNotes(r.controller->remembered(world_.now()), world_.now());
      // Back with its cube after a fruitless trip: wait before the next one.
      // Back off exponentially after fruitless trips in a row (at most 32 x the mean).
      const SimTime wait =
          r.carrying ? exponential(r.rng, config_.backoffSeconds * (1 << std::min(r.fruitless, 5)))
                     : fromSeconds(config_.pickupSeconds);
      if (r.carrying) ++r.fruitless;
      later(id, wait, [this, id] { enter(id); });
      return;
    }
    // At the site: the freshest cache it can touch decides, with the rules.
    if (depositAllowed(r)) {
      logState(r, RobotMode::kDepositing);
      later(id, fromSeconds(config_.depositSeconds), [this, id] { deposit(id); });
    } else {
      giveUp(r, r.site);
      decide(id);
    }
  }

  bool depositAllowed(Robot& r) {
    const SiteSet* freshest = nullptr;
    Cell from;
    for (const Cell& h : touchedHolders(r.cell)) {
      const SiteSet* s = caches_.freshest(h, world_.now());
      if (s && (!freshest || s->epoch > freshest->epoch)) {
        freshest = s;
        from = h;
      }
    }
    if (!freshest || !caches_.holds(*freshest, from, r.site)) return false;
    if (space_.hasRobot(r.site) || manhattan(r.cell, r.site) != 1) return false;
    if (world_.physical().checkPlacement(r.site) != PlacementVerdict::kLegal) return false;
    r.siteEpoch = freshest->epoch;
    return true;
  }

  void deposit(int id) {
    Robot& r = robot(id);
    if (!depositAllowed(r)) {  // it changed while the robot was placing
      giveUp(r, r.site);
      decide(id);
      return;
    }
    world_.deposit(r.site, r.id, r.siteEpoch);
    space_.setCube(r.site);
    caches_.addHolder(r.site, world_.now());
    lastDeposit_ = world_.now();
    ++r.record.deposits;
    recordPositions();
    r.fruitless = 0;
    r.carrying = false;
    r.controller->deposited(r.site);
    // The new cube reports itself until the planner acknowledges.
    const std::string reporter = fmt::format("cube({},{},{})", r.site.x, r.site.y, r.site.z);
    pending_[reporter] = reports_.send({world_.now(), reporter, 1, r.site, r.siteEpoch});
    goHome(id);
  }

  void goHome(int id) {
    Robot& r = robot(id);
    r.mode = Mode::kReturning;
    logState(r, RobotMode::kToDepot);
    // The nearest depot whose cell it can reach now (its own first if its controller says so).
    std::vector<int> order(depots_.size());
    for (std::size_t d = 0; d < order.size(); ++d) order[d] = static_cast<int>(d);
    std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
      return manhattan(depots_[static_cast<std::size_t>(a)], r.cell) <
             manhattan(depots_[static_cast<std::size_t>(b)], r.cell);
    });
    if (r.controller->returnsToItsDepot()) {
      // The depot it left from first, where it rubs out its own mark; while its door is busy,
      // it steps aside and looks again (kHomeTries times, then any depot will do).
      std::stable_partition(order.begin(), order.end(), [&](int d) { return d == r.depot; });
      const Cell own = depots_[static_cast<std::size_t>(r.depot)];
      if (own != r.cell && !space_.isFree(own) && r.homeTries < kHomeTries) {
        ++r.homeTries;
        wander(id, [this, id] { goHome(id); });
        return;
      }
    }
    for (int d : order) {
      const Cell home = depots_[static_cast<std::size_t>(d)];
      if (home != r.cell && !space_.isFree(home)) continue;
      if (travelTo(id, home, RobotRoute::Reason::kToDepot)) {
        r.depot = d;
        return;
      }
    }
    // No way home now (crowded): step aside at random, so as not to block a site or a path.
    wander(id, [this, id] { goHome(id); });
  }

  // One random step to a free neighbour (or a short wait if there is none), then `next`.
  void wander(int id, std::function<void()> next) {
    Robot& r = robot(id);
    // Free neighbours, but not what its controller keeps clear (known sites: standing there
    // would block a deposit).
    std::vector<Cell> moves;
    for (const Cell& d : kFaceOffsets) {
      const Cell n = r.cell + d;
      if (space_.isFree(n) && !r.controller->keepsClear(n)) moves.push_back(n);
    }
    if (moves.empty()) {
      later(id, fromSeconds(config_.waitStepSeconds + r.rng.uniform01()), std::move(next));
      return;
    }
    const Cell to = moves[r.rng.uniformBelow(moves.size())];
    space_.setRobot(r.cell, false);
    space_.setRobot(to, true);
    const double seconds = stepSeconds(r.cell, to, config_.motion);
    robotLog_.moved(id, world_.now(), r.cell, std::span<const Cell>(&to, 1), r.carrying,
                    RobotRoute::Reason::kStep);
    r.cell = to;
    r.record.distance += 1;
    touch(r);
    later(id, fromSeconds(seconds), std::move(next));
  }

  // Every robot's cell after the 1st, 2nd, 4th, 8th, ... deposit (SwarmRun::positionChecks).
  void recordPositions() {
    const int64_t n = static_cast<int64_t>(run_.placements.size());
    if (n <= 0 || (n & (n - 1)) != 0) return;
    for (const Robot& r : robots_) {
      run_.positionChecks.push_back({world_.now(), r.id, r.onLattice, r.cell});
    }
  }

  SwarmConfig config_;
  uint64_t seed_;
  SwarmRun run_;
  ConstructionWorld world_;
  WorkArea area_;
  ClimbableSpace space_;
  MotionPlanner motion_;
  StructureCaches caches_;
  LossyLink reportLink_;
  ReportSender reports_;
  RobotPopulation population_;
  MessageBus bus_;
  PlannerNode node_;
  PlannerService service_;
  StallRescue stalls_;
  EventLogWriter* log_;  // the planner's log, which also records robot failures
  RobotLog robotLog_;    // every robot's routes and states, into log_ and the live bus
  bool started_ = false;
  std::vector<Cell> depots_;
  std::vector<DepotPatch> patches_;  // one per depot, in the same order
  std::vector<Robot> robots_;
  std::unordered_map<std::string, ReportSender::Handle> pending_;
  SimTime lastDeposit_ = 0;
  int32_t worldTargetVersion_ = 0;  // the planner's target version the world holds
  SimTime lastPublication_ = 0;
  int64_t cacheMessages_ = 0;  // site-set deliveries to caches
  int64_t cacheMessagesLost_ = 0;
};

}  // namespace

SwarmRun runSwarm(const AssemblyState& state, SamplingPlanner planner, const SwarmConfig& config,
                  uint64_t seed, EventLogWriter* log,
                  const std::function<void(std::size_t)>& onProgress, MessageBus* robotBus) {
  config.validate();
  initOmplOnce(seed);
  Swarm swarm(state, std::move(planner), config, seed, log, onProgress, robotBus);
  return swarm.run();
}

}  // namespace swarmbuild
