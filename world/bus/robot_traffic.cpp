#include "world/bus/robot_traffic.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdlib>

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
    Track& t = robots_[s->robot];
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
    t.state = *s;
    return;
  }
  const auto* r = std::get_if<RobotRoute>(&message);
  if (r == nullptr) return;
  Track& t = robots_[r->robot];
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
}

std::optional<Cell> RobotTraffic::position(const std::string& name, SimTime t) const {
  const auto it = robots_.find(name);
  if (it == robots_.end()) return std::nullopt;
  const Track& track = it->second;
  if (track.state && !onLattice(track.state->mode)) return track.state->position;
  if (track.route) return cellAt(*track.route, t);
  if (track.state) return track.state->position;
  return std::nullopt;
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
