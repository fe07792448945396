#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"
#include "world/event_queue.hpp"
#include "world/stop_reason.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

/// One deposit, as it happened in the world.
struct DepositRecord {
  int step = 0;  ///< 1, 2, 3, ... in the world's order.
  SimTime t = 0;
  Cell cell;
  int robot = 0;
  int64_t siteEpoch = -1;  ///< The site set the robot acted on.
};

/// What every run of a transport model records, whatever moves the cubes. A dead state is
/// absorbing (cubes are never removed), so a run that completes never passed through one;
/// `deadAt` is the first deposit after which a witness of death was seen (deathWitness), and
/// `finalLive` says whether a completion of the final state was found.
struct TransportRun {
  std::vector<DepositRecord> placements;
  bool complete = false;
  StopReason stopReason = StopReason::kNoEventLeft;
  SimTime totalTime = 0;
  int deadStates = 0;         ///< 1 if the world reached a dead state, else 0.
  std::optional<int> deadAt;  ///< Step after which the death witness appeared.
  std::string deadWitness;    ///< What made it dead.
  bool finalLive = true;
  int invalidPlacements = 0;  ///< Deposits the rules forbid (robots check, so 0).
  int64_t messagesSent = 0;
  int64_t messagesLost = 0;
  int64_t messagesDuplicated = 0;
  int64_t plans = 0;               ///< Site sets the planner node published.
  std::vector<double> planMillis;  ///< Wall-clock planning time per plan (figures only).
  ReportCounters counters;         ///< The planner node's, at the end.
};

/// A witness that `state` is dead, if one of the cheap kinds is found: an unfilled target cell
/// with both neighbours filled along an axis, or unfilled target cells along a lattice line
/// between two filled ones (the last of them could never be inserted), looked for on the
/// lines through `around`. Empty if none is found (which does not prove the state live).
std::string deathWitness(const AssemblyState& state, Cell around);

/// Runs of Algorithm 1 the end-of-run liveness check tries before it calls a state dead.
inline constexpr int kFinalLivenessAttempts = 16;

class TransportModel;

/// The world a transport model acts in: the simulated clock and its event queue, the physical
/// truth of what is built, and the run's record. The model moves cubes and talks to the
/// planner node; the world places them, keeps the deposits, watches for dead states and runs
/// the loop. Not thread safe.
class ConstructionWorld {
 public:
  /// The truth starts as `state`; `record` (the model's, outliving the world) is filled in;
  /// `seed` is the run's master seed; `onProgress(assembled)` runs after each deposit.
  ConstructionWorld(const AssemblyState& state, uint64_t seed, TransportRun& record,
                    std::function<void(std::size_t)> onProgress = {});

  EventQueue& queue() { return queue_; }
  SimTime now() const { return queue_.now(); }
  /// What is physically built (not what the planner knows).
  const AssemblyState& physical() const { return physical_; }
  TransportRun& record() { return *record_; }
  uint64_t seed() const { return seed_; }

  /// Robot `robot`, acting on site set `siteEpoch`, puts a cube at `cell` now. Refused, and
  /// counted as invalid, unless the rules allow it; else placed, recorded as the next deposit
  /// and checked for a death witness. Returns whether the cube was placed.
  bool deposit(Cell cell, int robot, int64_t siteEpoch);
  /// The target changes to `target` (accepted by the planner: it holds every built cube).
  void retarget(const ShapeMap& target) { physical_.setTarget(target); }
  /// True when the next event lies beyond `limit` (the time limit of a run).
  bool nextEventAfter(SimTime limit) const { return !queue_.empty() && queue_.nextTime() > limit; }

  /// The loop every transport model shares: model.start(), then one event at a time until
  /// model.stopReason() gives a reason (asked before each event) or no event is left; then the
  /// record's end (complete, total time, the liveness check of an incomplete final state with
  /// kFinalLivenessAttempts runs of Algorithm 1 seeded deriveSeed(seed, "final")), and
  /// model.finish(). Once per world.
  void run(TransportModel& model);

 private:
  AssemblyState physical_;
  uint64_t seed_;
  TransportRun* record_;
  std::function<void(std::size_t)> onProgress_;
  EventQueue queue_;
};

/// One way cubes arrive at promoted sites, in simulated time: the seam every arrival mechanism
/// plugs into (the asynchronous deposit model, the robot swarm, a physical tank). A model owns
/// its moving parts (robots, links, the planner node's side) and drives the planner node; it
/// schedules its events on world.queue() and places cubes with world.deposit(). Its run is
/// ConstructionWorld::run(model). See docs/architecture.md.
class TransportModel {
 public:
  virtual ~TransportModel() = default;
  /// Before the first event: the first plan, robots joining, periodic events.
  virtual void start() = 0;
  /// Why the run must end now, if it must. Asked before every event; it may be asked often.
  virtual std::optional<StopReason> stopReason() = 0;
  /// After the last event and the world's end-of-run checks: final messages, the model's own
  /// figures into its record.
  virtual void finish() {}
};

}  // namespace swarmbuild
