#pragma once

#include "maps/cell.hpp"
#include "planner/assembly_run.hpp"
#include "planner/assembly_state.hpp"
#include "planner/calibrated_estimate.hpp"
#include "planner/config_fields.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// The site set of a plan: `plan` of stage `epoch` (seed `seed`) made at `utime` on `state`.
/// The one conversion used by every planner of a run (OnlineAssembly's log, PlannerNode).
SiteSet toSiteSet(const StagePlan& plan, int64_t epoch, uint64_t seed, SimTime utime,
                  const AssemblyState& state, int32_t targetVersion);

/// The parameters of a planner node that are not the planner's (PlannerConfig): its name on the
/// bus and the lease of its sites. One field list for every command that runs a node.
struct PlannerNodeConfig {
  std::string name = "planner";  ///< Its name in its status messages.
  /// Lease of a published site, seconds: 0 is the paper's sequential protocol; positive, the
  /// asynchronous one of DESIGN.md section 3 (PlannerNode::setLease).
  double leaseSeconds = 0;

  void validate() const { validateFields(*this); }

  /// The field list (planner/config_fields.hpp).
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.text("name", self.name, "The planner's name in its status messages");
    v.field("lease", self.leaseSeconds,
            "Lease of a published site, seconds. 0: the paper's sequential protocol (each site "
            "set replaces the last); positive: sites stay outstanding until reported built, and "
            "new sites are safe together with them (DESIGN.md section 3)",
            FieldCheck{1e-6, 1e12, false, false, 0,
                       "a number of seconds, 0 (the sequential protocol) or from 1e-06 to 1e+12"});
  }
};

/// The central planner as a service, without any transport: placement reports, target
/// changes, rate updates and censuses go in; site sets and statuses come out. It keeps the
/// assembled state as it is told, plans stage `epoch` with stageSeed(seed, epoch) and the same
/// SamplingPlanner as OnlineAssembly, so that a log of its inputs and outputs can be replayed
/// and each site set reproduced exactly.
///
/// Bad reports are handled, counted (ReportCounters) and never crash it:
/// - duplicate (reporter, seq): ignored; an older seq than the newest from that reporter is
///   counted as reordered and handled normally; gaps in seq are counted as missing until filled;
/// - late (placed before a placement already applied): counted, handled normally;
/// - outside the target: recorded (status.offTarget), not part of the state;
/// - already full: ignored;
/// - forbidden by the rules (not insertable, unreachable): a conflict, recorded; the cube is
///   applied anyway, since it is physically there, and planning carries on from that truth (if
///   no sequence is found any more, the node is dead and its status says so);
/// - touching nothing known (a report overtaken by a later one resting on it): held, and
///   applied as soon as a cube next to it is known.
/// Deterministic: the same inputs in the same order give the same outputs. Not thread safe.
class PlannerNode {
 public:
  /// A node called `name` planning for `state` (whose assembled cubes are those built at its
  /// start), with `planner`, and stage seeds from the master `seed`.
  PlannerNode(std::string name, AssemblyState state, SamplingPlanner planner, uint64_t seed);

  /// How long a published site stays valid, simulated microseconds. 0 (the default): the
  /// paper's sequential protocol, each site set replaces the last at once and nothing is
  /// outstanding (reporters act on the newest set only, one placement at a time). Positive:
  /// the asynchronous protocol of DESIGN.md section 3: a site stays outstanding until it is
  /// reported built, every site set renews the outstanding sites (expiry = utime + lease), and
  /// with joint site safety new sites are safe together with them.
  void setLease(SimTime lease) { lease_ = lease; }
  SimTime lease() const { return lease_; }
  /// The calibrated estimate recorded with each stage (docs/estimator.md), on by default.
  /// Computed only under the sequential protocol (lease 0), where each site set is one stage
  /// of the Gillespie process, from its own streams deriveSeed(deriveSeed(seed, "calibrated"),
  /// epoch): it changes no site set and no message.
  void setCalibratedEstimate(CalibratedEstimateConfig config) {
    calibrated_ = CalibratedEstimator(config);
  }

  // --- Inputs. None throws for bad content: it is counted and described in the status. ---
  ReportOutcome onPlacement(const PlacementReport& report);
  /// A kRequest is applied or refused at once (applyTargetChange); kInForce (another planner's
  /// announcement) is ignored: nullopt.
  std::optional<ChangeOutcome> onTargetChange(const TargetChange& change);
  /// New planner rates (refused, and counted, unless each E[k] is positive and finite).
  ChangeOutcome onRates(const RateUpdate& update);
  /// Adds every cube of the census that the node did not know (all at once: a census has no
  /// order, so no rule conflict is defined); cubes outside the target are recorded, cubes not
  /// connected to the ground through known cubes are held.
  void onCensus(const Census& census);
  /// Bytes on an input channel that did not decode.
  void onUndecodable(std::string_view channel, std::string_view error);
  /// A robot fault. kRobotStalled: a dead robot stands in `cell` (an obstacle); the cell is
  /// never promoted, nor renewed if outstanding, until a kRobotRecovered names it (kept in the
  /// outstanding sites if it was one: an old lease may still let a robot fill it once it is
  /// clear). kRobotAbandoned: the dead robot stays for good: the cell is blocked and leaves
  /// the target, with every cell that can then no longer reach the ground through the target
  /// (abandonCell). Returns false for the kinds it does not act on (ignored).
  bool onFault(const FaultEvent& fault);
  /// Moves the node's clock on to `t` (never back): a time source telling it the time when
  /// no message does (for instance before re-publishing its sites with fresh leases).
  void tick(SimTime t) { advanceClock(t); }
  /// Dispatches an input by type. Returns false for a message the node does not act on
  /// (site sets, statuses, target announcements, robot states, faults onFault ignores).
  bool receive(const Message& message);

  // --- Outputs. ---
  /// True when the state, target or rates changed since the last plan (and before the first),
  /// or a plan was requested.
  bool needsPlan() const { return needsPlan_; }
  /// Asks for a plan at the next opportunity although nothing changed: a time source renewing
  /// the leases of the outstanding sites after a quiet spell. The plan is an ordinary stage
  /// (logged, reproduced by a replay).
  void requestPlan() { needsPlan_ = true; }
  /// Plans stage nextEpoch() now and returns its site set. With joint site safety the set
  /// holds the new sites, then every outstanding one again (renewed: count 0), and the new
  /// ones are jointly safe with them (SamplingPlanner::plan); with kNone, the new ones only.
  SiteSet plan();
  /// Takes a logged site set as this node's next plan without sampling (restoring from a log).
  /// Throws Error unless its epoch is nextEpoch().
  void adopt(const SiteSet& logged);
  /// The status now. `state` is derived (complete, dead, else running).
  PlannerStatus status() const;

  /// The name in its status messages.
  const std::string& name() const { return name_; }
  /// What it knows to be built, and the target in force.
  const AssemblyState& state() const { return state_; }
  /// Its planner (configuration, and the rates it costs with now).
  const SamplingPlanner& planner() const { return planner_; }
  /// The master seed of its stage seeds.
  uint64_t seed() const { return seed_; }
  /// The node's simulated clock: the latest utime it has been told.
  SimTime now() const { return now_; }
  /// The epoch the next plan gets (0 before the first).
  int64_t nextEpoch() const { return nextEpoch_; }
  /// 0 for the first target, +1 per accepted target change.
  int32_t targetVersion() const { return targetVersion_; }
  /// True when the last plan found no sequence (every sample stuck): a dead state.
  bool dead() const { return dead_; }
  /// How every input was handled so far.
  const ReportCounters& counters() const { return counters_; }
  /// The last site set planned or adopted, if any.
  const std::optional<SiteSet>& lastSiteSet() const { return lastSiteSet_; }
  /// Sites published and not yet known to be built, in publication order (a support order):
  /// the cells that robots may still fill, whatever the node decides next.
  const std::vector<Cell>& outstanding() const { return outstanding_; }
  /// Cells where a dead robot stands now (faults), in cell order: never promoted.
  std::vector<Cell> blockedCells() const { return {blocked_.begin(), blocked_.end()}; }
  /// Target cells given up for good (kRobotAbandoned faults), in the order they were dropped:
  /// each abandoned cell, then the cells that depended on it in cell order.
  const std::vector<Cell>& unbuildable() const { return unbuildable_; }
  /// Reported cubes held back (touching nothing yet), in cell order.
  std::vector<Cell> heldCells() const;
  /// Reported cells outside the target, in cell order.
  std::vector<Cell> offTargetCells() const;
  /// Conflicting placements so far (the rules forbade them), in the order received.
  const std::vector<PlacementRecord>& conflicts() const { return conflicts_; }
  /// The run so far as OnlineAssembly reports one: placements applied (stage = the site-set
  /// epoch they named), stages planned or adopted, changes; complete, dead, times.
  AssemblyRun history() const;

 private:
  struct ReporterSequence {
    int64_t contiguous = 0;    // every seq <= contiguous was received
    int64_t newest = 0;        // the highest seq received
    std::set<int64_t> beyond;  // received seqs above contiguous
  };

  void advanceClock(SimTime t);
  bool promoted(int64_t epoch, Cell cell) const;
  // Places a reported cube by the rules' verdict; does not release held cubes.
  ReportOutcome applyCube(Cell cell, const PlacementReport& report);
  void releaseHeld();
  void addAll(std::vector<Cell> cells);  // known, connected cubes, no rule check
  void dropOutstanding(Cell cell);       // the cell joined the state
  // Throws Error when an outstanding site is outside `target` or not safe in it (kJoint).
  void refuseIfOutstandingUnsafe(const ShapeMap& target) const;
  void record(const SiteSet& sites);
  // Drops the unfilled target cell `cell`, where a robot stays for good, and the cells left
  // without a way to the ground through the target (a target change); false if refused.
  bool abandonCell(Cell cell);
  // The change of state_'s target to `cells` (named `source`) as applyTargetChange decides it,
  // refused (the reason in the outcome) while an outstanding site is unsafe in it; not counted
  // or recorded.
  ChangeOutcome tryTargetChange(std::vector<Cell> cells, const std::string& source);
  // After a target change: held cubes whose cells left the target are off-target now.
  void moveHeldOffTarget();

  std::string name_;
  AssemblyState state_;
  SamplingPlanner planner_;
  uint64_t seed_;
  SimTime now_ = 0;
  SimTime newestReport_ = 0;  // latest utime of a report handled (for `late`)
  int64_t nextEpoch_ = 0;
  int32_t targetVersion_ = 0;
  bool needsPlan_ = true;
  bool dead_ = false;
  int32_t changesAccepted_ = 0;
  int32_t changesRefused_ = 0;
  ReportCounters counters_;
  std::string detail_;
  std::map<std::string, ReporterSequence> reporters_;
  std::map<Cell, PlacementReport> held_;
  std::map<Cell, PlacementReport> offTarget_;  // the first report of each
  std::vector<std::vector<Cell>> sitesByEpoch_;
  std::optional<SiteSet> lastSiteSet_;
  std::vector<Cell> outstanding_;  // published, not yet in state_, in publication order
  std::set<Cell> blocked_;         // a dead robot stands there (faults)
  std::vector<Cell> unbuildable_;  // dropped from the target for good (abandonCell)
  std::string abandonBase_;        // the target's name before the first cell was dropped
  SimTime lease_ = 0;
  CalibratedEstimator calibrated_;
  std::vector<PlacementRecord> placements_;
  std::vector<PlacementRecord> conflicts_;
  std::vector<StageRecord> stages_;
  std::vector<ChangeOutcome> changes_;
  std::array<int, 3> configurationCounts_{};
  SimTime latestPlacement_ = 0;  // latest utime of a cube applied
};

}  // namespace swarmbuild
