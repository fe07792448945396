#pragma once

#include "maps/cell.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_world.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "planner/time_estimate.hpp"

#include <array>
#include <cstdint>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace swarmbuild {

/// The messages between robots, structure and planner, as the rest of the code sees them. On
/// the wire they are the LCM types of lcmtypes/ (package kMessagePackage);
/// world/bus/message_codec is the one place that converts. Every message carries `utime`,
/// simulated microseconds.

/// The LCM package of the message types. The version is part of the name: a change to any
/// type gets a new package, so logs written with the old one stay readable with its types.
inline constexpr std::string_view kMessagePackage = "swarmbuild_v1";

/// The channels. Each carries exactly one message type.
namespace channels {
inline constexpr std::string_view kPlacement = "SWARMBUILD_PLACEMENT";     ///< PlacementReport
inline constexpr std::string_view kSites = "SWARMBUILD_SITES";             ///< SiteSet
inline constexpr std::string_view kStatus = "SWARMBUILD_STATUS";           ///< PlannerStatus
inline constexpr std::string_view kTarget = "SWARMBUILD_TARGET";           ///< TargetChange
inline constexpr std::string_view kRates = "SWARMBUILD_RATES";             ///< RateUpdate
inline constexpr std::string_view kCensus = "SWARMBUILD_CENSUS";           ///< Census
inline constexpr std::string_view kRobotState = "SWARMBUILD_ROBOT_STATE";  ///< RobotState
inline constexpr std::string_view kRobotRoute = "SWARMBUILD_ROBOT_ROUTE";  ///< RobotRoute
inline constexpr std::string_view kFault = "SWARMBUILD_FAULT";             ///< FaultEvent
inline constexpr std::string_view kWorld = "SWARMBUILD_WORLD";             ///< WorldRecord

/// The planner's answer to each placement report it handled.
inline constexpr std::string_view kPlacementAck = "SWARMBUILD_PLACEMENT_ACK";  ///< PlacementAck
}  // namespace channels

/// A cube was placed: who, where, when, and the reporter's sequence number.
struct PlacementReport {
  SimTime utime = 0;     ///< When the cube was placed.
  std::string reporter;  ///< Who placed it; unique on the bus.
  int64_t seq = 0;       ///< 1, 2, 3, ... per reporter; a report may be sent more than once.
  Cell cell;
  int64_t siteEpoch = -1;  ///< The site set the reporter acted on; -1 if none.

  friend bool operator==(const PlacementReport&, const PlacementReport&) = default;
};

/// What became of one placement report (PlannerNode::onPlacement, PlacementAck).
enum class ReportOutcome : int8_t {
  kApplied,      ///< Legal: the cube is now part of the state.
  kConflict,     ///< The rules forbid it: recorded, and the cube applied anyway (it is there).
  kHeld,         ///< Touches neither the ground nor a known cube: held until one is known.
  kDuplicate,    ///< (reporter, seq) seen before: ignored.
  kAlreadyFull,  ///< The cell already holds a cube: ignored.
  kNotInTarget,  ///< Outside the target: recorded, not part of the state.
  kMalformed,    ///< Empty reporter, seq < 1 or utime < 0: ignored.
};

/// The planner's answer to one placement report it handled (duplicates included), so that a
/// reporter can resend a report until it is acknowledged. Not written to the event log.
struct PlacementAck {
  SimTime utime = 0;     ///< The planner's clock after handling the report.
  std::string reporter;  ///< The report's reporter.
  int64_t seq = 0;       ///< The report's sequence number.
  Cell cell;             ///< The report's cell.
  ReportOutcome outcome = ReportOutcome::kApplied;

  friend bool operator==(const PlacementAck&, const PlacementAck&) = default;
};

/// The promoted sites of one planner stage, with their statistics and the time estimate.
struct SiteSet {
  SimTime utime = 0;          ///< The planner's clock when it planned.
  int64_t epoch = 0;          ///< Stage index, one per plan.
  uint64_t seed = 0;          ///< stageSeed(master seed, epoch).
  int32_t targetVersion = 0;  ///< 0 for the first target, +1 per accepted change.
  int32_t assembled = 0;      ///< Cubes known to be built when planned.
  int32_t remaining = 0;      ///< Target cubes still to build.
  PlanStatus status = PlanStatus::kOk;
  int32_t samples = 0;
  int32_t failedSamples = 0;
  int32_t candidates = 0;        ///< Distinct start cells that sampling found.
  std::vector<Candidate> sites;  ///< In the heuristic's order.
  TimeEstimate estimate;
};

/// What a planner node is doing.
enum class NodeState : int8_t { kStarting, kRunning, kComplete, kDead, kStopped };

/// How a planner handled what it was told; see lcmtypes/report_counters_t.lcm for each field.
struct ReportCounters {
  int64_t received = 0;
  int64_t applied = 0;
  int64_t duplicate = 0;
  int64_t reordered = 0;
  int64_t missing = 0;  ///< A gauge: sequence numbers not received so far.
  int64_t late = 0;
  int64_t notInTarget = 0;
  int64_t alreadyFull = 0;
  int64_t conflict = 0;
  int64_t unsupported = 0;
  int64_t offSite = 0;
  int64_t malformed = 0;
  int64_t undecodable = 0;
  int64_t censusCubes = 0;

  friend bool operator==(const ReportCounters&, const ReportCounters&) = default;

  /// The field list: f(name, counter, words) for each counter, in the order of
  /// lcmtypes/report_counters_t.lcm. `name` is its field there and its key in summary.json;
  /// `words` what the one-line summary calls it. The codec, the replay's comparison, the JSON
  /// and the line all come from it.
  template <class Self, class F>
  static void forEachCounter(Self& self, F&& f) {
    f("received", self.received, "received");
    f("applied", self.applied, "applied");
    f("duplicate", self.duplicate, "duplicate");
    f("reordered", self.reordered, "reordered");
    f("missing", self.missing, "missing");
    f("late", self.late, "late");
    f("not_in_target", self.notInTarget, "not in target");
    f("already_full", self.alreadyFull, "already full");
    f("conflict", self.conflict, "conflicts");
    f("unsupported", self.unsupported, "unsupported");
    f("off_site", self.offSite, "off-site");
    f("malformed", self.malformed, "malformed");
    f("undecodable", self.undecodable, "undecodable");
    f("census_cubes", self.censusCubes, "cubes from censuses");
  }
};

/// The planner's state, configuration and counters.
struct PlannerStatus {
  SimTime utime = 0;
  NodeState state = NodeState::kStarting;
  std::string node;    ///< The planner's name.
  std::string detail;  ///< One line: the latest notable event.
  int64_t epoch = -1;  ///< Last published epoch; -1 before the first.
  int32_t targetVersion = 0;
  std::string target;  ///< The target's source.
  int32_t targetCubes = 0;
  int32_t assembled = 0;
  int32_t remaining = 0;
  int32_t held = 0;       ///< Reported cubes that touch nothing yet.
  int32_t offTarget = 0;  ///< Distinct reported cells outside the target.
  PlannerConfig planner;  ///< samples, sites, heuristic (threads is not sent).
  AttachmentRates rates;  ///< What the planner costs with.
  uint64_t seed = 0;      ///< The master seed.
  int32_t changesAccepted = 0;
  int32_t changesRefused = 0;
  ReportCounters reports;
  SimTime lease = 0;  ///< Lease of a published site; 0: the sequential protocol.
};

/// Whether a target message asks for a change or announces the target in force.
enum class TargetKind : int8_t { kRequest, kInForce };

/// A target structure: a change request, or the planner announcing its target.
struct TargetChange {
  SimTime utime = 0;
  TargetKind kind = TargetKind::kRequest;
  int32_t version = -1;  ///< kInForce: its version; kRequest: -1.
  std::string source;
  std::vector<Cell> cells;
};

/// New expected attachment times for the planner.
struct RateUpdate {
  SimTime utime = 0;
  AttachmentRates rates;  ///< Name and E[k], seconds; the planner checks them.
};

/// The cubes physically present. The planner adds those it did not know; it removes none.
struct Census {
  SimTime utime = 0;
  std::string source;       ///< Who took it, or the shape map it came from.
  std::vector<Cell> cells;  ///< Any order.
};

/// What a robot is doing. In a depot (off the lattice): kIdle, kPickingUp, kBackingOff,
/// kWaiting; on the lattice: kToDepot, kCarrying, kDepositing, kFailed (stalled there, an
/// obstacle, replaced or not); kGone: failed off the lattice (vanished, or in a depot);
/// kReplaced: gone, and a new robot came in its place. The values are lcmtypes/robot_state_t.lcm's
/// MODE_*.
enum class RobotMode : int8_t {
  kIdle,
  kToDepot,
  kCarrying,
  kDepositing,
  kFailed,
  kPickingUp,
  kBackingOff,
  kWaiting,
  kGone,
  kReplaced,
};

/// "idle", "to depot", "carrying", "depositing", "failed", "picking up", "backing off",
/// "waiting", "gone", "replaced".
const char* robotModeName(RobotMode mode);
/// Whether a robot in `mode` stands on the lattice (takes a cell there).
inline bool onLattice(RobotMode mode) {
  return mode == RobotMode::kToDepot || mode == RobotMode::kCarrying ||
         mode == RobotMode::kDepositing || mode == RobotMode::kFailed;
}

/// "idle", "to depot", "carrying", "depositing", "failed"; "unknown" for a value that names no
/// mode (the modes are 0, 1, 2, ... up to the first "unknown").
const char* robotModeName(RobotMode mode);

/// A robot's state, as it reports it.
struct RobotState {
  SimTime utime = 0;
  std::string robot;  ///< Its name (the reporter name of its placement reports).
  RobotMode mode = RobotMode::kIdle;
  Cell position;           ///< The cell it stands in.
  bool carrying = false;   ///< Holds a cube.
  Cell goal;               ///< The site it heads for, when carrying.
  int64_t siteEpoch = -1;  ///< The cached site set it acts on; -1 if none.
  int32_t deposits = 0;    ///< Cubes placed so far.

  friend bool operator==(const RobotState&, const RobotState&) = default;
};

/// A robot's route (lcmtypes/robot_route_t.lcm): the cells it passes through and when it enters
/// each. Its position at time t is the last cell entered at or before t; the route holds until
/// the robot's next route message. A kEnd message cuts the route short at `utime`: the robot
/// stands in cells[0] from then on.
struct RobotRoute {
  enum class Kind : int8_t { kRoute, kEnd };
  /// Why a route was planned (kRoute) or why it ended (kEnd).
  enum class Reason : int8_t {
    kToSite,   ///< Planned to a free face of a site (OMPL).
    kToDepot,  ///< Planned to a depot (OMPL).
    kResumed,  ///< The rest of a route, after waiting for a robot in the way.
    kStep,     ///< One random step (exploring, or stepping aside).
    kBlocked,  ///< End: a robot in the way.
    kReplan,   ///< End: the structure changed under the route.
    kFailed,   ///< End: the robot failed.
    kLeft,     ///< End: it left the lattice.
  };
  SimTime utime = 0;  ///< When planned, or when it ends.
  std::string robot;
  Kind kind = Kind::kRoute;
  Reason reason = Reason::kToSite;
  bool carrying = false;
  Cell goal;                     ///< The site (kToSite).
  std::vector<Cell> cells;       ///< Face neighbours in order; kEnd: the one cell it stands in.
  std::vector<SimTime> enterAt;  ///< When it enters each cell, non-decreasing.

  friend bool operator==(const RobotRoute&, const RobotRoute&) = default;
};

/// "to site", "to depot", "resumed", "step", "blocked", "replan", "failed", "left".
const char* routeReasonName(RobotRoute::Reason reason);

/// Something went wrong in the swarm. The planner acts on three kinds (PlannerNode::onFault):
/// kRobotStalled (a dead robot stands in `cell`, an obstacle, until a kRobotRecovered names
/// the cell), kRobotRecovered and kRobotAbandoned (a dead robot stays in `cell` for good).
enum class FaultKind : int8_t {
  kRobotFailed,
  kRobotRecovered,
  kDepositFailed,
  kMessageLost,
  kModuleFailed,
  kRobotStalled,
  kRobotAbandoned
};

/// A fault, as the robot or module concerned reports it.
struct FaultEvent {
  SimTime utime = 0;
  FaultKind kind = FaultKind::kRobotFailed;
  std::string source;  ///< The robot or module.
  Cell cell;           ///< Where, if it applies.
  std::string detail;  ///< One line.
};

/// The world whose rules a run used (planner/lattice_world.hpp). Only runs in a world other
/// than the 3-D one log it, first, before the planner's start records; a log without one is a
/// 3-D run.
struct WorldRecord {
  SimTime utime = 0;
  LatticeWorld world = LatticeWorld::k3d;

  friend bool operator==(const WorldRecord&, const WorldRecord&) = default;
};

/// Any message; its type fixes its channel.
using Message = std::variant<PlacementReport, SiteSet, PlannerStatus, TargetChange, RateUpdate,
                             Census, RobotState, FaultEvent, PlacementAck, WorldRecord, RobotRoute>;

/// The channel a message travels on.
std::string_view channelOf(const Message& message);
/// Its utime.
SimTime utimeOf(const Message& message);

/// Short names for texts: "running", "dead", ... (PlanStatus: see sequence_generator.hpp).
std::string_view toString(NodeState state);
/// "applied", "duplicate", "not in target", ...
std::string_view toString(ReportOutcome outcome);

}  // namespace swarmbuild
