#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/config_fields.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"
#include "world/transport_model.hpp"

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
  void validate() const { validateFields(*this); }

  /// The field list (planner/config_fields.hpp): flags, checks and summary keys come from it.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("robots", self.robots, "Depositors", checks::between(1, 100000, "1 to 100000"));
    v.field("trip-time", self.tripSeconds, "Mean seconds between a robot's visits",
            checks::kPositiveSeconds);
    v.field("lease", self.leaseSeconds, "Lease of a published site, seconds",
            checks::kPositiveSeconds);
    v.field("message-delay", self.messageDelay, "Mean one-way delay, seconds",
            checks::kSecondsAtLeastZero);
    v.field("message-loss", self.messageLoss, "Probability a message is lost",
            checks::kProbability);
    v.field("duplication", self.duplication, "Probability a delivered message arrives twice",
            checks::kProbability);
    v.field("retry", self.retrySeconds, "Seconds between re-sent deposit reports",
            checks::kPositiveSeconds);
    v.field("republish", self.republishSeconds,
            "Seconds between re-sent site sets when nothing is reported", checks::kPositiveSeconds);
    v.field("robot-failure-rate", self.robotFailureRate,
            "Failures per robot-hour (a failed robot vanishes with its cube)",
            checks::kFailureRate);
    v.field("replace-after", self.replaceAfterSeconds,
            "Seconds until a failed robot is replaced; negative: never", checks::kAnySeconds);
    v.field("max-time", self.maxSeconds, "Simulated time limit, seconds", checks::kPositiveSeconds);
  }
};

/// Per robot.
struct RobotRecord {
  int trips = 0;  ///< Visits to the structure.
  int deposits = 0;
  int giveUps = 0;        ///< Visits with no valid cached site (the cube is kept).
  SimTime failedAt = -1;  ///< When it failed; -1 if it did not.
};

/// How a run went: the record every transport model keeps, and the protocol's own figures.
struct AsyncRun : TransportRun {
  std::vector<RobotRecord> robots;
  double meanNewSitesPerPlan = 0;
  double meanPublishedSites = 0;  ///< New plus renewed, per site set.
  int maxOutstanding = 0;
};

/// Runs one asynchronous assembly of `state`'s target from `state`, with `planner` (its
/// site-safety switch decides whether the outstanding sites are planned around), and the
/// master `seed`. Deterministic: the same inputs give the same placements. `onMessage`, if
/// set, receives every site set and report the planner node handles, in order (for the
/// event log). `onProgress` gets the number of cubes assembled after each deposit.
AsyncRun runAsyncAssembly(const AssemblyState& state, SamplingPlanner planner,
                          const AsyncConfig& config, uint64_t seed,
                          const std::function<void(SimTime, const Message&)>& onMessage = {},
                          const std::function<void(std::size_t)>& onProgress = {});

}  // namespace swarmbuild
