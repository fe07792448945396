#pragma once

#include "planner/sim_time.hpp"

#include <cstdint>
#include <functional>
#include <queue>
#include <vector>

namespace swarmbuild {

/// A discrete-event engine in simulated time: actions run in the order of (time, sequence
/// number), the sequence number being the order in which they were scheduled, so that equal
/// times repeat exactly. Never reads the wall clock. An action may schedule more actions (not
/// in the past). Not thread safe.
class EventQueue {
 public:
  using Action = std::function<void()>;

  /// The time of the action running now (or of the last one run).
  SimTime now() const { return now_; }
  /// Schedules `action` at `t` (clamped to now(): nothing runs in the past).
  void at(SimTime t, Action action) {
    queue_.push({t < now_ ? now_ : t, next_++, std::move(action)});
  }
  /// Schedules `action` `delay` after now().
  void after(SimTime delay, Action action) { at(now_ + delay, std::move(action)); }
  bool empty() const { return queue_.empty(); }
  std::size_t pending() const { return queue_.size(); }
  /// Time of the next action; only when !empty().
  SimTime nextTime() const { return queue_.top().t; }
  /// Runs the next action. Returns false if there was none.
  bool step() {
    if (queue_.empty()) return false;
    Entry e = queue_.top();
    queue_.pop();
    now_ = e.t;
    ++processed_;
    e.action();
    return true;
  }
  /// Actions run so far.
  uint64_t processed() const { return processed_; }

 private:
  struct Entry {
    SimTime t;
    uint64_t seq;
    Action action;
  };
  struct Later {
    bool operator()(const Entry& a, const Entry& b) const {
      return a.t != b.t ? a.t > b.t : a.seq > b.seq;
    }
  };
  std::priority_queue<Entry, std::vector<Entry>, Later> queue_;
  SimTime now_ = 0;
  uint64_t next_ = 0;
  uint64_t processed_ = 0;
};

}  // namespace swarmbuild
