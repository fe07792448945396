#pragma once

#include "agents/motion_planner.hpp"
#include "agents/robot_controller.hpp"
#include "agents/work_area.hpp"
#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/config_fields.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/robot_population.hpp"
#include "world/transport_model.hpp"

#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild {

class EventLogWriter;
class MessageBus;

/// The automatic margin with the "waiting" controller is that of at most this many robots.
inline constexpr int kWaitingCrowd = 100;

/// The swarm of DESIGN.md section 4. Seconds and cells unless stated.
struct SwarmConfig {
  int robots = 10;  ///< Robots at the start, 1 to 100,000.
  /// Cube sources on the work area's rim; 0: automatic, max(4, robots / 25) but at most a
  /// third of the rim.
  int depots = 0;
  /// Cells around the target's footprint; -1: automatic, max(3, ceil(sqrt(robots) / 2)), so that
  /// a crowd has room (with the "waiting" controller, robots counted up to kWaitingCrowd).
  int margin = -1;
  int cacheRadius = 3;           ///< Sites a cache holds: within this Chebyshev distance; -1: all.
  double leaseSeconds = 300;     ///< A published site's lease.
  double messageDelay = 0.5;     ///< Mean delay of a site set to each cache (exponential).
  double messageLoss = 0;        ///< Probability a cache misses a site set, [0, 1).
  double reportDelay = 0.5;      ///< Mean delay of a report or acknowledgement (exponential).
  double reportLoss = 0;         ///< Probability a report or acknowledgement is lost, [0, 1).
  double retrySeconds = 5;       ///< A report is sent again this often until acknowledged.
  double republishSeconds = 60;  ///< The planner re-plans (renewing leases) after this quiet.
  /// 0: the planner re-plans at once after each report (or other input). More: a re-plan the
  /// planner needs waits this long, so that everything arriving meanwhile is planned for once.
  double replanWindowSeconds = 0;
  double pickupSeconds = 2;    ///< Loading a cube at a depot.
  double depositSeconds = 2;   ///< Placing a cube.
  double patienceSeconds = 8;  ///< Waiting for a robot in the way before re-planning.
  /// A robot blocked by another looks again after this; at a busy depot exit, or with no free
  /// neighbour to step to, after this plus a uniform draw in [0, 1) s.
  double waitStepSeconds = 0.5;
  /// A robot that has not deposited this long after leaving its depot takes its cube back
  /// and waits there (exponential, mean `backoffSeconds`) before it tries again: crowds thin
  /// themselves out instead of locking up.
  double tripPatienceSeconds = 300;
  double backoffSeconds = 60;
  double robotFailureRate = 0;  ///< Failures per robot-hour (exponential lifetimes).
  FailureMode failureMode = FailureMode::kStall;
  double replaceAfterSeconds = -1;  ///< A failed robot is replaced from a depot; < 0: never.
  /// A robot stalled on the lattice is carried off to a depot after this; < 0: never, and a
  /// target cell it stands in is given up (SwarmRun::unbuildableCells).
  double rescueAfterSeconds = -1;
  double noProgressSeconds = 20000;    ///< Stop when no cube is placed for this long.
  double maxSeconds = 1e7;             ///< Simulated time limit.
  int headroom = 2;                    ///< Cells above the target's top in the work area.
  std::string controller = "waiting";  ///< Robot behaviour: a name of controllerNames().
  double avoidSeconds = 20;            ///< How long a robot passes over a site it gave up on.
  int sitesPerDecision = 3;            ///< Sites a robot tries (routes) per decision, at most.
  /// "waiting": robots out per promoted site, over all depots (agents/depot_patch.hpp).
  double robotsPerSite = 8;
  double depotWaitSeconds = 10;  ///< "waiting": a robot held in a depot looks again after this.
  double markLifeSeconds = 900;  ///< A robot's mark in its depot's patch fades after this.
  MotionPlannerConfig motion;

  /// The margin and depot count in force for `robots` (resolving the automatic values).
  int marginInForce() const;
  int depotsInForce(std::size_t rimCells) const;

  /// Throws Error naming the flag and value when out of range.
  void validate() const { validateFields(*this); }

  /// The field list (planner/config_fields.hpp): flags, checks and summary keys come from it.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("robots", self.robots, "Robots at the start",
            checks::between(1, 100000, "1 to 100000"));
    v.field("depots", self.depots, "Cube depots on the work area's rim; 0: max(4, robots / 25)",
            checks::atLeast(0, "at least 1, or 0 for automatic"));
    v.field("margin", self.margin,
            "Work area: cells around the footprint; -1: max(3, ceil(sqrt(robots) / 2)), robots "
            "counted up to 100 with the waiting controller",
            checks::between(-1, 1024, "cells 0 to 1024, or -1 for automatic"));
    v.field("headroom", self.headroom, "Work area: cells above the target's top",
            checks::between(1, 1024, "1 to 1024 cells"));
    v.field("cache-radius", self.cacheRadius,
            "Sites each cube's cache holds: within this many cells; -1: all",
            FieldCheck{2, checks::kInf, false, true, -1,
                       "2 or more cells (a robot next to a site must read it), or -1 for every "
                       "site"});
    v.field("lease", self.leaseSeconds, "Lease of a published site, seconds",
            checks::kPositiveSeconds);
    v.field("message-delay", self.messageDelay, "Mean delay of a site set to each cache, seconds",
            checks::kSecondsAtLeastZero);
    v.field("message-loss", self.messageLoss, "Probability that a cache misses a site set",
            checks::kProbability);
    v.field("report-delay", self.reportDelay,
            "Mean delay of a deposit report or acknowledgement, seconds",
            checks::kSecondsAtLeastZero);
    v.field("report-loss", self.reportLoss, "Probability that a report or acknowledgement is lost",
            checks::kProbability);
    v.field("retry", self.retrySeconds, "Seconds between re-sent reports",
            checks::kPositiveSeconds);
    v.field("republish", self.republishSeconds,
            "Seconds without a plan after which the planner plans again, renewing the leases",
            checks::kPositiveSeconds);
    v.field("replan-window", self.replanWindowSeconds,
            "Seconds a needed re-plan waits, so that the reports arriving meanwhile are planned "
            "for at once (0: a re-plan after each report)",
            checks::kSecondsAtLeastZero);
    v.field("pickup-time", self.pickupSeconds, "Seconds to load a cube at a depot",
            checks::kSecondsAtLeastZero);
    v.field("deposit-time", self.depositSeconds, "Seconds to place a cube",
            checks::kSecondsAtLeastZero);
    v.field("patience", self.patienceSeconds,
            "Seconds a robot waits for another in its way before re-planning",
            checks::kPositiveSeconds);
    v.field("wait-step", self.waitStepSeconds,
            "Seconds a blocked robot waits before it looks again (plus U(0,1) s at a busy depot "
            "exit or with no free neighbour)",
            checks::kPositiveSeconds);
    v.field("trip-patience", self.tripPatienceSeconds,
            "Seconds without a deposit before a robot takes its cube back to a depot",
            checks::kPositiveSeconds);
    v.field("backoff", self.backoffSeconds,
            "Mean seconds a robot back from a fruitless trip waits in the depot",
            checks::kSecondsAtLeastZero);
    v.field("robot-failure-rate", self.robotFailureRate, "Failures per robot-hour",
            checks::kFailureRate);
    v.choice("failure-mode", self.failureMode,
             "stall (stays as an obstacle, its cube lost) or vanish",
             FieldChoice<FailureMode>{
                 parseFailureMode, [](const FailureMode& m) { return std::string(toString(m)); }});
    v.field("replace-after", self.replaceAfterSeconds,
            "Seconds until a failed robot is replaced from a depot; negative: never",
            checks::kAnySeconds);
    v.field("rescue-after", self.rescueAfterSeconds,
            "Seconds until a robot stalled on the lattice is carried off to a depot; negative: "
            "never (a target cell it stands in is reported unbuildable, the rest is built)",
            checks::kAnySeconds);
    v.field("no-progress", self.noProgressSeconds,
            "Stop when no cube has been placed for this many seconds", checks::kPositiveSeconds);
    v.field("max-time", self.maxSeconds, "Simulated time limit, seconds", checks::kPositiveSeconds);
    v.choice("controller", self.controller,
             "Robot behaviour: waiting (as nearest, and it waits in the depot while the depot's "
             "marks show its share of robots out), nearest (the nearest site it knows of) or "
             "oldest (the site it has known longest and still believes open)",
             FieldChoice<std::string>{parseControllerName,
                                      [](const std::string& name) { return name; }});
    v.field("avoid-time", self.avoidSeconds, "Seconds a robot passes over a site it gave up on",
            checks::kSecondsAtLeastZero);
    v.field("sites-per-decision", self.sitesPerDecision,
            "Sites a robot tries to route to per decision, at most",
            checks::between(1, 1000, "1 to 1000"));
    v.field("robots-per-site", self.robotsPerSite,
            "waiting controller: robots out per promoted site, shared among the depots",
            FieldCheck{0, 10000, true, false, {}, "more than 0 and at most 10000 robots"});
    v.field("depot-wait", self.depotWaitSeconds,
            "waiting controller: seconds before a robot held in a depot looks again",
            checks::kPositiveSeconds);
    v.field("mark-life", self.markLifeSeconds,
            "Seconds until a robot's mark in its depot's patch fades", checks::kPositiveSeconds);
    MotionPlannerConfig::visitFields(self.motion, v);
  }
};

/// Per robot.
struct SwarmRobotRecord {
  int trips = 0;  ///< Cubes picked up.
  int deposits = 0;
  int giveUps = 0;         ///< Sites abandoned (no longer promoted, filled, or no route).
  int retreats = 0;        ///< Trips abandoned after tripPatienceSeconds (cube kept).
  int depotWaits = 0;      ///< Times it waited in a depot before leaving (its controller's rule).
  int replans = 0;         ///< Routes planned again (blocked, structure changed).
  double distance = 0;     ///< Cells travelled.
  double busySeconds = 0;  ///< Time on the lattice.
  SimTime failedAt = -1;   ///< -1 if it did not fail.
};

/// Where a robot was at a moment of the run (SwarmRun::positionChecks).
struct RobotPositionCheck {
  SimTime t = 0;
  int robot = 0;  ///< Its id (robot-ID in the log).
  bool onLattice = false;
  Cell cell;  ///< Where it stands, when on the lattice.
};

/// How a swarm run went (see runSwarm): the record every transport model keeps, and the
/// swarm's own figures. Stop reasons: complete (once the planner knows it too; of the target
/// less its unbuildable cells), planner dead, no robot left, blocked by stalled robots (no
/// progress while a stalled robot stands in an unfilled target cell), no progress, time limit.
/// Messages: site-set deliveries to caches, reports and acknowledgements.
struct SwarmRun : TransportRun {
  std::vector<SwarmRobotRecord> robots;
  int64_t motionPlans = 0;     ///< OMPL queries.
  int64_t motionFailures = 0;  ///< Queries without an exact route.
  int64_t motionNotFound = 0;  ///< Of those, where a route exists but OMPL found none in time.
  std::vector<double> motionMillis;  ///< Wall-clock time per OMPL query (a figure only).
  int maxRobotsOnLattice = 0;
  int64_t depotWaits = 0;  ///< Waits in depots, all robots (SwarmRobotRecord::depotWaits).
  /// Target cells given up because a robot stalled in one for good (no rescue), with the cells
  /// that depended on them (PlannerNode::unbuildable): the run builds the rest.
  std::vector<Cell> unbuildableCells;
  int robotsRescued = 0;  ///< Stalled robots carried off the lattice (rescueAfterSeconds).
  int depots = 0;         ///< Depots laid out on the rim.
  /// Depots whose door a failed robot stands on when the run ends: no robot leaves or enters
  /// them any more. A robot stalled for good on a door moves that door (depotDoorsMoved), so
  /// one stays held only while no free rim cell is left for it.
  int depotDoorsHeld = 0;
  /// New doors opened because a robot stalled for good on a depot's door.
  int depotDoorsMoved = 0;
  /// Every robot's cell just after the 1st, 2nd, 4th, 8th, ... deposit: a check of the
  /// positions rebuilt from the log (RobotTraffic).
  std::vector<RobotPositionCheck> positionChecks;
};

/// Runs the swarm on `state`'s target with `planner` (joint site safety unless told otherwise)
/// and the master `seed`. Every report, acknowledgement and site set goes over an in-process
/// LCM bus (memq://) between the structure and a PlannerNode in a PlannerService, whose event
/// log goes to `log` if given, with every robot's routes and states (agents/robot_log.hpp);
/// those go to `robotBus` too, if given (a live bus, for lcm-spy). Deterministic for a seed
/// (wall-clock figures aside).
SwarmRun runSwarm(const AssemblyState& state, SamplingPlanner planner, const SwarmConfig& config,
                  uint64_t seed, EventLogWriter* log = nullptr,
                  const std::function<void(std::size_t placed)>& onProgress = {},
                  MessageBus* robotBus = nullptr);

}  // namespace swarmbuild
