// A carrying robot of the swarm and the promotion sites (agents/swarm_internal.hpp): what the
// caches it touches tell its controller, the controller's decision carried out (a route to a
// face of a site, a look around, or home with the cube), and the deposit, which the freshest
// cache it touches and the rules must allow.
#include "agents/swarm_internal.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <string>
#include <vector>

namespace swarmbuild::swarm_internal {

void Swarm::touch(Robot& r) {
  r.controller->sense(senses(r), touched_.sightings(r.cell, world_.now()),
                      [this](Cell c) { return world_.physical().isAssembled(c); });
}

void Swarm::giveUp(Robot& r, Cell site) {
  r.controller->giveUp(site, senses(r));
  ++r.record.giveUps;
}

void Swarm::decide(int id) {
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

void Swarm::explore(int id) {
  Robot& r = robot(id);
  touch(r);
  if (r.controller->readyToDecide(senses(r))) {
    decide(id);
    return;
  }
  wander(id, [this, id] { explore(id); });
}

void Swarm::arrivedAtSite(int id) {
  Robot& r = robot(id);
  // At the site: the freshest cache it can touch decides, with the rules.
  if (depositAllowed(r)) {
    logState(r, RobotMode::kDepositing);
    later(id, fromSeconds(config_.depositSeconds), [this, id] { deposit(id); });
  } else {
    giveUp(r, r.site);
    decide(id);
  }
}

bool Swarm::depositAllowed(Robot& r) {
  const TouchedCaches::Freshest freshest = touched_.freshest(r.cell, world_.now());
  if (!freshest.sites || !caches_.holds(*freshest.sites, freshest.holder, r.site)) return false;
  if (space_.hasRobot(r.site) || manhattan(r.cell, r.site) != 1) return false;
  if (world_.physical().checkPlacement(r.site) != PlacementVerdict::kLegal) return false;
  r.siteEpoch = freshest.sites->epoch;
  return true;
}

void Swarm::deposit(int id) {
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

}  // namespace swarmbuild::swarm_internal
