#include "agents/robot_log.hpp"

#include "world/bus/event_log.hpp"
#include "world/bus/message_bus.hpp"

#include <fmt/format.h>

#include <utility>

namespace swarmbuild {

std::string RobotLog::robotName(int id) { return fmt::format("robot-{}", id); }

RobotLog::Track& RobotLog::track(int id) {
  const auto i = static_cast<std::size_t>(id);
  if (i >= tracks_.size()) tracks_.resize(i + 1);
  return tracks_[i];
}

void RobotLog::send(SimTime now, const Message& message) {
  if (log_ != nullptr) log_->write(now, message);
  if (live_ != nullptr) live_->publish(message);
}

void RobotLog::added(int id, SimTime now, Cell depot, bool replacement) {
  if (!enabled()) return;
  if (replacement && !failedNotReplaced_.empty()) {
    const int old = failedNotReplaced_.front();
    failedNotReplaced_.pop_front();
    const RobotState& was = track(old).last;
    // One stalled on the lattice stays there, failed: an obstacle still.
    if (was.mode == RobotMode::kGone) {
      state(old, now, RobotMode::kReplaced, was.position, false, Cell{}, was.siteEpoch,
            was.deposits);
    }
  }
  state(id, now, RobotMode::kPickingUp, depot, false, Cell{}, -1, 0);
}

void RobotLog::state(int id, SimTime now, RobotMode mode, Cell position, bool carrying, Cell goal,
                     int64_t siteEpoch, int deposits) {
  if (!enabled()) return;
  Track& t = track(id);
  if (t.sent && t.last.mode == mode && t.last.carrying == carrying && t.last.goal == goal) return;
  if ((mode == RobotMode::kFailed || mode == RobotMode::kGone) && !t.failed) {
    t.failed = true;
    failedNotReplaced_.push_back(id);
  }
  t.last = RobotState{now, robotName(id), mode, position, carrying, goal, siteEpoch, deposits};
  t.sent = true;
  ++states_;
  send(now, Message{t.last});
}

void RobotLog::sendRoute(int id, SimTime now, std::vector<Cell> cells, RobotRoute::Reason reason,
                         bool carrying, Cell goal) {
  // The swarm's clock: the first step at once, each next one after the step before it took.
  std::vector<SimTime> enterAt(cells.size(), now);
  for (std::size_t k = 2; k < cells.size(); ++k) {
    enterAt[k] = enterAt[k - 1] + fromSeconds(stepSeconds(cells[k - 2], cells[k - 1], speeds_));
  }
  Track& t = track(id);
  RobotRoute route{now,   robotName(id), RobotRoute::Kind::kRoute, reason, carrying, goal,
                   cells, enterAt};
  t.cells = std::move(cells);
  t.enterAt = std::move(enterAt);
  t.taken = 0;
  ++routes_;
  send(now, Message{std::move(route)});
}

void RobotLog::planned(int id, SimTime now, std::span<const Cell> cells, RobotRoute::Reason reason,
                       bool carrying, Cell goal) {
  if (!enabled() || cells.empty()) return;
  sendRoute(id, now, std::vector<Cell>(cells.begin(), cells.end()), reason, carrying, goal);
}

void RobotLog::moved(int id, SimTime now, Cell from, std::span<const Cell> ahead, bool carrying,
                     RobotRoute::Reason reason) {
  if (!enabled() || ahead.empty()) return;
  Track& t = track(id);
  const std::size_t next = t.taken + 1;
  if (next < t.cells.size() && t.cells[next] == ahead.front() && t.enterAt[next] == now &&
      t.cells.size() - next == ahead.size()) {
    t.taken = next;  // as the route said
    return;
  }
  std::vector<Cell> cells{from};
  cells.insert(cells.end(), ahead.begin(), ahead.end());
  sendRoute(id, now, std::move(cells), reason, carrying, t.last.goal);
  track(id).taken = 1;
}

void RobotLog::stopped(int id, SimTime now, Cell where, RobotRoute::Reason reason) {
  if (!enabled()) return;
  Track& t = track(id);
  if (t.taken + 1 >= t.cells.size()) return;  // nothing left of it to cut
  t.cells = {where};
  t.enterAt = {now};
  t.taken = 0;
  ++routes_;
  send(now, Message{RobotRoute{now,
                               robotName(id),
                               RobotRoute::Kind::kEnd,
                               reason,
                               t.last.carrying,
                               Cell{},
                               {where},
                               {now}}});
}

}  // namespace swarmbuild
