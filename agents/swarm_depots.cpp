// The swarm's depots (agents/swarm_internal.hpp): where they stand on the work area's rim, a
// robot leaving through its depot's door when its controller, reading the depot's patch, lets
// it go, the way home (its own depot first if its controller says so), and the wait inside:
// loading a cube, or backing off after a fruitless trip.
#include "agents/swarm_internal.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstddef>
#include <vector>

namespace swarmbuild::swarm_internal {
namespace {

// A robot going home to its own depot looks this many times at a busy door before any depot will
// do.
constexpr int kHomeTries = 20;

SimTime exponential(Rng& rng, double meanSeconds) {
  return meanSeconds > 0 ? fromSeconds(rng.exponential(1.0 / meanSeconds)) : 0;
}

}  // namespace

void Swarm::layOutDepots() {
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
}

void Swarm::reopenDoor(Cell cell) {
  const auto held = std::find(depots_.begin(), depots_.end(), cell);
  if (held == depots_.end()) return;
  const std::vector<Cell> rim = area_.rimGroundCells();
  const Cell* best = nullptr;
  for (const Cell& c : rim) {
    if (!space_.isFree(c) || std::find(depots_.begin(), depots_.end(), c) != depots_.end()) {
      continue;
    }
    if (best == nullptr || manhattan(c, cell) < manhattan(*best, cell)) best = &c;
  }
  if (best == nullptr) return;
  *held = *best;
  patches_[static_cast<std::size_t>(held - depots_.begin())].moveDoor(*best);
  ++run_.depotDoorsMoved;
}

void Swarm::enter(int id) {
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
    later(id, fromSeconds(config_.waitStepSeconds + r.rng.uniform01()), [this, id] { enter(id); });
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

void Swarm::goHome(int id) {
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

void Swarm::arrivedHome(int id) {
  Robot& r = robot(id);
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
}

}  // namespace swarmbuild::swarm_internal
