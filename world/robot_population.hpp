#pragma once

#include "planner/random.hpp"
#include "planner/sim_time.hpp"
#include "world/event_queue.hpp"

#include <cstddef>
#include <functional>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// What a failed robot leaves behind.
enum class FailureMode {
  kStall,   ///< It stays where it is, an obstacle for ever; its cube is lost.
  kVanish,  ///< It disappears with its cube.
};
std::string_view toString(FailureMode mode);
/// Parses "stall" or "vanish"; throws Error naming the value otherwise.
FailureMode parseFailureMode(std::string_view text);

/// The robots of a run as a population: who is alive, exponential lifetimes, and replacement
/// of the failed after a fixed time. Robots are numbered 0, 1, 2, ... in the order they join;
/// what a robot does, and what its failure leaves behind, is the simulator's.
class RobotPopulation {
 public:
  struct Config {
    double failureRate = 0;           ///< Failures per robot-hour (exponential lifetimes), >= 0.
    double replaceAfterSeconds = -1;  ///< A failed robot is replaced after this; < 0: never.
  };
  /// `onFail(id)` runs when robot `id` fails (after it is counted as failed); `onReplace()`
  /// when a replacement is due: it should add() a robot. `queue` must outlive the population.
  RobotPopulation(EventQueue& queue, Config config, std::function<void(int)> onFail,
                  std::function<void()> onReplace);

  /// A new robot, alive; returns its id (the number of robots before it).
  int add();
  /// Draws robot `id`'s lifetime from `rng` (nothing when the failure rate is 0) and schedules
  /// its failure. Separate from add() so that the caller decides the order of its draws.
  void scheduleFailure(int id, Rng& rng);
  /// Robot `id` fails now, if it is alive: counted, onFail, then its replacement scheduled.
  void fail(int id);

  bool alive(int id) const { return failedAt_[static_cast<std::size_t>(id)] < 0; }
  /// When robot `id` failed; -1 if it has not.
  SimTime failedAt(int id) const { return failedAt_[static_cast<std::size_t>(id)]; }
  int size() const { return static_cast<int>(failedAt_.size()); }
  int aliveCount() const { return alive_; }
  /// True when every robot has failed and no replacement is due: nobody will act again.
  bool extinct() const { return alive_ == 0 && replacementsDue_ == 0; }

 private:
  EventQueue* queue_;
  Config config_;
  std::function<void(int)> onFail_;
  std::function<void()> onReplace_;
  std::vector<SimTime> failedAt_;
  int alive_ = 0;
  int replacementsDue_ = 0;
};

}  // namespace swarmbuild
