// A robot of the swarm moving over the structure (agents/swarm_internal.hpp): OMPL routes and
// the steps along them, waiting for a robot in the way, planning again when the structure
// changed, and the random step aside.
#include "agents/swarm_internal.hpp"

#include <chrono>
#include <span>
#include <utility>

namespace swarmbuild::swarm_internal {

bool Swarm::travelTo(int id, Cell goal, RobotRoute::Reason why, Cell site) {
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
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count());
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

void Swarm::step(int id) {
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

void Swarm::resume(int id) {
  Robot& r = robot(id);
  if (r.mode == Mode::kReturning) {
    goHome(id);
  } else {
    decide(id);
  }
}

void Swarm::arrived(int id) {
  if (robot(id).mode == Mode::kReturning) {
    arrivedHome(id);
  } else {
    arrivedAtSite(id);
  }
}

void Swarm::wander(int id, std::function<void()> next) {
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

}  // namespace swarmbuild::swarm_internal
