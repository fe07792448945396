#include "world/bus/robot_traffic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>
#include <limits>

namespace swarmbuild {

namespace {

std::string cellText(Cell c) { return fmt::format("({},{},{})", c.x, c.y, c.z); }

bool faceNeighbours(Cell a, Cell b) {
  return std::abs(a.x - b.x) + std::abs(a.y - b.y) + std::abs(a.z - b.z) == 1;
}

}  // namespace

Cell RobotTraffic::cellAt(const RobotRoute& route, SimTime t) {
  // The last cell entered at or before t (the first before the route starts).
  const auto it = std::upper_bound(route.enterAt.begin(), route.enterAt.end(), t);
  const std::size_t k =
      it == route.enterAt.begin() ? 0 : static_cast<std::size_t>(it - route.enterAt.begin()) - 1;
  return route.cells[std::min(k, route.cells.size() - 1)];
}

bool RobotTraffic::standsAt(const RobotRoute& route, SimTime t, Cell c) {
  // At the moment of a step the robot may not have taken it yet.
  return cellAt(route, t) == c || cellAt(route, t - 1) == c;
}

void RobotTraffic::problem(const std::string& where, const std::string& what) {
  problems_.push_back(where.empty() ? what : fmt::format("{}: {}", where, what));
}

void RobotTraffic::take(const Message& message, const std::string& where) {
  if (const auto* s = std::get_if<RobotState>(&message)) {
    ++states_;
    settleBefore(s->utime);
    Track& t = track(s->robot);
    if (s->utime < t.last) {
      problem(where,
              fmt::format("{}: state at {} after a message at {}", s->robot, s->utime, t.last));
    }
    t.last = std::max(t.last, s->utime);
    if (onLattice(s->mode) && t.route && t.state && onLattice(t.state->mode)) {
      const Cell c = cellAt(*t.route, s->utime);
      if (!standsAt(*t.route, s->utime, s->position)) {
        problem(where, fmt::format("{}: {} at {}, where its route has it at {}", s->robot,
                                   robotModeName(s->mode), cellText(s->position), cellText(c)));
      }
    }
    if (!onLattice(s->mode) && s->mode != RobotMode::kGone && s->mode != RobotMode::kReplaced) {
      ++depots_[s->position];
    }
    // Onto the lattice from a depot: it stands where its state says until its next route.
    if (onLattice(s->mode) && !(t.state && onLattice(t.state->mode))) t.route.reset();
    t.state = *s;
    mayMove(s->utime, t.index);
    return;
  }
  const auto* r = std::get_if<RobotRoute>(&message);
  if (r == nullptr) return;
  settleBefore(r->utime);
  Track& t = track(r->robot);
  const std::string who = fmt::format("{}: route at {}", r->robot, r->utime);
  if (r->utime < t.last) problem(where, fmt::format("{} after a message at {}", who, t.last));
  t.last = std::max(t.last, r->utime);
  if (r->cells.empty() || r->cells.size() != r->enterAt.size()) {
    problem(where, fmt::format("{}: {} cells, {} times", who, r->cells.size(), r->enterAt.size()));
    return;
  }
  if (r->kind == RobotRoute::Kind::kEnd) {
    ++ends_;
  } else {
    ++routes_;
  }
  if (r->enterAt.front() != r->utime) {
    problem(where, fmt::format("{}: enters its first cell at {}", who, r->enterAt.front()));
  }
  for (std::size_t k = 1; k < r->cells.size(); ++k) {
    if (!faceNeighbours(r->cells[k - 1], r->cells[k])) {
      problem(where, fmt::format("{}: cells {} {} and {} {} are not face neighbours", who, k - 1,
                                 cellText(r->cells[k - 1]), k, cellText(r->cells[k])));
    }
    if (r->enterAt[k] < r->enterAt[k - 1]) {
      problem(where, fmt::format("{}: enters cell {} at {}, before cell {} at {}", who, k,
                                 r->enterAt[k], k - 1, r->enterAt[k - 1]));
    }
  }
  // It starts (or ends) where it stands: where its route had it, or where its state put it.
  std::optional<Cell> was;
  if (t.route && t.state && onLattice(t.state->mode)) {
    was = cellAt(*t.route, r->utime);
  } else if (t.state) {
    was = t.state->position;
  }
  if (was && !(t.route && t.state && onLattice(t.state->mode)
                   ? standsAt(*t.route, r->utime, r->cells.front())
                   : *was == r->cells.front())) {
    problem(where, fmt::format("{} starts at {}, where the robot is at {}", who,
                               cellText(r->cells.front()), cellText(*was)));
  }
  t.route = *r;
  mayMove(r->utime, t.index);
  for (const SimTime enter : r->enterAt) {
    if (enter > r->utime) mayMove(enter, t.index);
  }
}

RobotTraffic::Track& RobotTraffic::track(const std::string& name) {
  const auto [it, fresh] = robots_.try_emplace(name);
  if (fresh) {
    it->second.name = name;
    it->second.index = static_cast<int>(byIndex_.size());
    byIndex_.push_back(&it->second);
  }
  return it->second;
}

std::optional<Cell> RobotTraffic::latticeCell(const Track& track, SimTime t) {
  if (track.state && !onLattice(track.state->mode)) return std::nullopt;
  if (track.route) return cellAt(*track.route, t);
  if (track.state) return track.state->position;
  return std::nullopt;
}

void RobotTraffic::mayMove(SimTime t, int index) {
  // A message from before a moment already checked (reported above) counts just after it.
  if (settled_ && t <= *settled_) t = *settled_ + 1;
  moves_.emplace(t, index);
}

void RobotTraffic::settleBefore(SimTime t) {
  std::vector<int> moving;
  while (!moves_.empty() && moves_.top().first < t) {
    const SimTime at = moves_.top().first;
    moving.clear();
    while (!moves_.empty() && moves_.top().first == at) {
      moving.push_back(moves_.top().second);
      moves_.pop();
    }
    settle(at, moving);
  }
}

void RobotTraffic::finish(SimTime end) {
  settleBefore(end == std::numeric_limits<SimTime>::max() ? end : end + 1);
}

void RobotTraffic::settle(SimTime t, std::vector<int>& moving) {
  settled_ = t;
  std::sort(moving.begin(), moving.end());
  moving.erase(std::unique(moving.begin(), moving.end()), moving.end());
  struct Move {
    Track* who;
    std::optional<Cell> from, to;
  };
  std::vector<Move> moves;
  for (const int index : moving) {
    Track* who = byIndex_[static_cast<std::size_t>(index)];
    const std::optional<Cell> to = latticeCell(*who, t);
    if (to != who->held) moves.push_back({who, who->held, to});
  }
  if (moves.empty()) return;
  // All leave, then all enter: one may enter a cell another left at this moment.
  for (const Move& m : moves) {
    if (!m.from) continue;
    const auto it = holder_.find(*m.from);
    if (it != holder_.end() && it->second == m.who->index) holder_.erase(it);
  }
  const auto when = [t] { return fmt::format("at {:.6f} s", toSeconds(t)); };
  for (Move& m : moves) {
    m.who->held = m.to;
    if (!m.to) continue;
    const auto [it, fresh] = holder_.try_emplace(*m.to, m.who->index);
    if (!fresh && it->second != m.who->index) {
      problem({}, fmt::format("{} and {} both in {} {}",
                              byIndex_[static_cast<std::size_t>(it->second)]->name, m.who->name,
                              cellText(*m.to), when()));
    }
  }
  // Robots that step one at a time into free cells never trade cells, nor move round a ring:
  // whoever stepped first found its cell taken.
  if (moves.size() < 2) return;
  std::unordered_map<Cell, std::size_t, CellHash> leftBy;
  for (std::size_t m = 0; m < moves.size(); ++m) {
    if (moves[m].from) leftBy[*moves[m].from] = m;
  }
  std::vector<bool> seen(moves.size(), false);
  for (std::size_t m = 0; m < moves.size(); ++m) {
    std::vector<std::size_t> chain{m};
    bool ring = false;
    while (!seen[m] && !ring && chain.size() <= moves.size()) {
      const Move& last = moves[chain.back()];
      const auto next = last.to ? leftBy.find(*last.to) : leftBy.end();
      if (next == leftBy.end()) break;  // it entered a cell no mover left: a chain's head
      ring = next->second == m;
      if (!ring) chain.push_back(next->second);
    }
    if (!ring) continue;
    std::string who;
    for (const std::size_t c : chain) {
      seen[c] = true;
      who += fmt::format("{}{} {} to {}", who.empty() ? "" : ", ", moves[c].who->name,
                         cellText(*moves[c].from), cellText(*moves[c].to));
    }
    problem({}, fmt::format("{} robots trade cells {}: {}", chain.size(), when(), who));
  }
}

std::optional<Cell> RobotTraffic::position(const std::string& name, SimTime t) const {
  const auto it = robots_.find(name);
  if (it == robots_.end()) return std::nullopt;
  const Track& track = it->second;
  if (track.state && !onLattice(track.state->mode)) return track.state->position;
  return latticeCell(track, t);
}

std::vector<RobotState> RobotTraffic::at(SimTime t) const {
  std::vector<RobotState> out;
  for (const auto& [name, track] : robots_) {
    if (!track.state) continue;
    RobotState s = *track.state;
    if (onLattice(s.mode) && track.route) s.position = cellAt(*track.route, t);
    out.push_back(std::move(s));
  }
  return out;
}

std::vector<Cell> RobotTraffic::depots() const {
  std::vector<Cell> out;
  for (const auto& [cell, n] : depots_) out.push_back(cell);
  return out;
}

}  // namespace swarmbuild
