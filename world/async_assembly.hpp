#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

/// The asynchronous deposit model of DESIGN.md section 3, without motion: R uncoordinated
/// depositors (robots) keep arriving at the structure with a cube, each reading its own cache
/// of site sets that reaches it over a lossy, delayed link; the central planner node hears of
/// deposits the same way. Parameters in seconds unless stated.
struct AsyncConfig {
  int robots = 10;                  ///< Depositors, 1 to 100,000.
  double tripSeconds = 30;          ///< Mean time between a robot's visits (exponential).
  double leaseSeconds = 120;        ///< A published site's lease (renewed by every site set).
  double messageDelay = 0.5;        ///< Mean one-way delay of every message (exponential).
  double messageLoss = 0;           ///< Probability that a message is lost, in [0, 1).
  double duplication = 0;           ///< Probability that a delivered message comes twice, [0, 1).
  double retrySeconds = 5;          ///< A deposit report is re-sent this often until acknowledged.
  double republishSeconds = 30;     ///< The planner re-sends its newest set this often.
  double robotFailureRate = 0;      ///< Failures per robot-hour (exponential lifetimes).
  double replaceAfterSeconds = -1;  ///< A failed robot is replaced after this; < 0: never.
  double maxSeconds = 1e7;          ///< Simulated time limit.

  /// Throws Error naming the flag and value when out of range.
  void validate() const;
};

/// One deposit, as it happened in the world (the asynchronous model and the swarm).
struct DepositRecord {
  int step = 0;  ///< 1, 2, 3, ... in the world's order.
  SimTime t = 0;
  Cell cell;
  int robot = 0;
  int64_t siteEpoch = -1;  ///< The site set the robot acted on.
};

/// Per robot.
struct RobotRecord {
  int trips = 0;  ///< Visits to the structure.
  int deposits = 0;
  int giveUps = 0;        ///< Visits with no valid cached site (the cube is kept).
  SimTime failedAt = -1;  ///< When it failed; -1 if it did not.
};

/// How a run went. A dead state is absorbing (cubes are never removed), so a run that
/// completes never passed through one; `deadAt` is the first deposit after which a witness
/// of death was seen (an unfilled target cell between two filled ones on a lattice line), and
/// `finalLive` says whether a completion of the final state was found.
struct AsyncRun {
  std::vector<DepositRecord> placements;
  std::vector<RobotRecord> robots;
  bool complete = false;
  std::string stopReason;  ///< "complete", "no robot left", "planner dead", "time limit".
  SimTime totalTime = 0;
  int deadStates = 0;         ///< 1 if the world reached a dead state, else 0.
  std::optional<int> deadAt;  ///< Step after which the death witness appeared.
  std::string deadWitness;    ///< What made it dead.
  bool finalLive = true;
  int invalidPlacements = 0;  ///< Deposits the rules forbid (robots check, so 0).
  int64_t messagesSent = 0;
  int64_t messagesLost = 0;
  int64_t messagesDuplicated = 0;
  int64_t plans = 0;
  double meanNewSitesPerPlan = 0;
  double meanPublishedSites = 0;  ///< New plus renewed, per site set.
  int maxOutstanding = 0;
  std::vector<double> planMillis;  ///< Wall-clock planning time per plan (figures only).
  ReportCounters counters;         ///< The planner node's.
};

/// Runs one asynchronous assembly of `state`'s target from `state`, with `planner` (its
/// site-safety switch decides whether the outstanding sites are planned around), and the
/// master `seed`. Deterministic: the same inputs give the same placements. `onMessage`, if
/// set, receives every site set and report the planner node handles, in order (for the
/// event log). `onProgress` gets (placed, total) now and then.
AsyncRun runAsyncAssembly(const AssemblyState& state, SamplingPlanner planner,
                          const AsyncConfig& config, uint64_t seed,
                          const std::function<void(SimTime, const Message&)>& onMessage = {},
                          const std::function<void(std::size_t, std::size_t)>& onProgress = {});

/// A witness that `state` is dead, if one of the cheap kinds is found: an unfilled target cell
/// with both neighbours filled along an axis, or unfilled target cells along a lattice line
/// between two filled ones (the last of them could never be inserted), looked for on the
/// lines through `around`. Empty if none is found (which does not prove the state live).
std::string deathWitness(const AssemblyState& state, Cell around);

}  // namespace swarmbuild
