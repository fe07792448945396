#include "world/bus/planner_node.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <type_traits>
#include <utility>

namespace swarmbuild {
namespace {

std::string describeReport(const PlacementReport& r) {
  return fmt::format("report {}#{} at {}", r.reporter, r.seq, toString(r.cell));
}

// The cells of `cells` joined through face neighbours in `cells` to a cell of `cells` for which
// `isSeed` holds, the seeds included.
template <class IsSeed>
std::set<Cell> reachedFromSeeds(const std::set<Cell>& cells, IsSeed isSeed) {
  std::set<Cell> reached;
  std::vector<Cell> queue;
  for (const Cell& c : cells) {
    if (isSeed(c) && reached.insert(c).second) queue.push_back(c);
  }
  for (std::size_t h = 0; h < queue.size(); ++h) {
    for (const Cell& d : kFaceOffsets) {
      const Cell n = queue[h] + d;
      if (cells.count(n) != 0 && reached.insert(n).second) queue.push_back(n);
    }
  }
  return reached;
}

std::vector<Cell> cellsOf(const std::map<Cell, PlacementReport>& reports) {
  std::vector<Cell> cells;
  for (const auto& [cell, report] : reports) cells.push_back(cell);
  return cells;
}

}  // namespace

SiteSet toSiteSet(const StagePlan& plan, int64_t epoch, uint64_t seed, SimTime utime,
                  const AssemblyState& state, int32_t targetVersion) {
  SiteSet s;
  s.utime = utime;
  s.epoch = epoch;
  s.seed = seed;
  s.targetVersion = targetVersion;
  s.assembled = static_cast<int32_t>(state.assembled().size());
  s.remaining = static_cast<int32_t>(state.remainingCount());
  s.status = plan.status;
  s.samples = plan.samples;
  s.failedSamples = plan.failedSamples;
  s.candidates = static_cast<int32_t>(plan.candidates.size());
  s.sites = plan.sites;
  s.estimate = plan.estimate;
  return s;
}

PlannerNode::PlannerNode(std::string name, AssemblyState state, SamplingPlanner planner,
                         uint64_t seed)
    : name_(std::move(name)), state_(std::move(state)), planner_(std::move(planner)), seed_(seed) {
  detail_ = fmt::format("planning for {} ({} cubes, {} built)", state_.target().source(),
                        state_.target().size(), state_.assembled().size());
}

void PlannerNode::advanceClock(SimTime t) { now_ = std::max(now_, t); }

bool PlannerNode::promoted(int64_t epoch, Cell cell) const {
  if (epoch < 0 || epoch >= static_cast<int64_t>(sitesByEpoch_.size())) return false;
  const std::vector<Cell>& sites = sitesByEpoch_[static_cast<std::size_t>(epoch)];
  return std::find(sites.begin(), sites.end(), cell) != sites.end();
}

ReportOutcome PlannerNode::onPlacement(const PlacementReport& r) {
  ++counters_.received;
  if (r.reporter.empty() || r.seq < 1 || r.utime < 0) {
    ++counters_.malformed;
    detail_ = fmt::format(
        "malformed report (reporter \"{}\", seq {}, utime {}): expected a reporter name, seq >= 1 "
        "and utime >= 0; ignored",
        r.reporter, r.seq, r.utime);
    return ReportOutcome::kMalformed;
  }
  advanceClock(r.utime);
  ReporterSequence& seq = reporters_[r.reporter];
  if (r.seq <= seq.contiguous || seq.beyond.count(r.seq) != 0) {
    ++counters_.duplicate;
    detail_ = describeReport(r) + ": a duplicate; ignored";
    return ReportOutcome::kDuplicate;
  }
  if (r.seq > seq.newest) {
    counters_.missing += r.seq - seq.newest - 1;
    seq.newest = r.seq;
  } else {
    // An older report overtaken by newer ones: it fills a gap.
    ++counters_.reordered;
    --counters_.missing;
  }
  if (r.seq == seq.contiguous + 1) {
    ++seq.contiguous;
    while (!seq.beyond.empty() && *seq.beyond.begin() == seq.contiguous + 1) {
      seq.beyond.erase(seq.beyond.begin());
      ++seq.contiguous;
    }
  } else {
    seq.beyond.insert(r.seq);
  }
  if (r.utime < newestReport_) ++counters_.late;
  newestReport_ = std::max(newestReport_, r.utime);

  if (!state_.target().contains(r.cell)) {
    if (!offTarget_.emplace(r.cell, r).second) {
      ++counters_.alreadyFull;
      detail_ = describeReport(r) + ": outside the target, and already reported; ignored";
      return ReportOutcome::kAlreadyFull;
    }
    ++counters_.notInTarget;
    detail_ = describeReport(r) + ": not a cell of the target; recorded, not planned for";
    return ReportOutcome::kNotInTarget;
  }
  if (state_.isAssembled(r.cell) || held_.count(r.cell) != 0) {
    ++counters_.alreadyFull;
    detail_ = describeReport(r) + ": the cell already holds a cube; ignored";
    return ReportOutcome::kAlreadyFull;
  }
  if (!promoted(r.siteEpoch, r.cell)) ++counters_.offSite;
  const ReportOutcome outcome = applyCube(r.cell, r);
  releaseHeld();
  return outcome;
}

ReportOutcome PlannerNode::applyCube(Cell cell, const PlacementReport& r) {
  const PlacementVerdict verdict = state_.checkPlacement(cell);
  SWARMBUILD_DEMAND(
      verdict != PlacementVerdict::kOutsideTarget && verdict != PlacementVerdict::kOccupied,
      fmt::format("{} reached the rules unchecked", describeReport(r)));
  if (verdict == PlacementVerdict::kUnsupported) {
    held_.emplace(cell, r);
    ++counters_.unsupported;
    detail_ = describeReport(r) +
              ": touches neither the ground nor a known cube; held until a cube next to it is "
              "known";
    return ReportOutcome::kHeld;
  }
  const int k = state_.configuration(cell);
  ReportOutcome outcome = ReportOutcome::kApplied;
  dropOutstanding(cell);
  if (verdict == PlacementVerdict::kLegal) {
    state_.place(cell);
  } else {
    // The rules forbid it, but the cube is there: plan from the physical truth. The cell
    // touches a known cube (it is not unsupported), so the state stays connected.
    std::vector<Cell> cells = state_.assembled();
    cells.push_back(cell);
    state_ = AssemblyState(state_.target(), cells, state_.world());
    ++counters_.conflict;
    detail_ = fmt::format("{}: {}; conflict recorded, cube applied", describeReport(r),
                          describe(verdict));
    outcome = ReportOutcome::kConflict;
  }
  // Reports carry seq >= 1; seq 0 marks a cube that a census told of.
  ++(r.seq == 0 ? counters_.censusCubes : counters_.applied);
  needsPlan_ = true;
  if (k >= 1 && k <= 3) ++configurationCounts_[static_cast<std::size_t>(k - 1)];
  const PlacementRecord record{static_cast<int>(state_.assembled().size()), r.utime, cell, k,
                               static_cast<int>(r.siteEpoch)};
  placements_.push_back(record);
  if (outcome == ReportOutcome::kConflict) conflicts_.push_back(record);
  latestPlacement_ = std::max(latestPlacement_, r.utime);
  return outcome;
}

void PlannerNode::releaseHeld() {
  for (bool changed = true; changed;) {
    changed = false;
    for (auto it = held_.begin(); it != held_.end(); ++it) {
      if (state_.checkPlacement(it->first) == PlacementVerdict::kUnsupported) continue;
      const auto [cell, report] = *it;
      held_.erase(it);
      applyCube(cell, report);
      changed = true;
      break;
    }
  }
}

void PlannerNode::addAll(std::vector<Cell> cells) {
  if (cells.empty()) return;
  std::vector<Cell> all = state_.assembled();
  all.insert(all.end(), cells.begin(), cells.end());
  state_ = AssemblyState(state_.target(), all, state_.world());
  for (const Cell& c : cells) dropOutstanding(c);
  counters_.censusCubes += static_cast<int64_t>(cells.size());
  needsPlan_ = true;
}

void PlannerNode::onCensus(const Census& census) {
  advanceClock(census.utime);
  // A census tells of cubes, not of reports: seq 0 and no site epoch.
  const auto told = [&census](Cell c) {
    return PlacementReport{census.utime, "census:" + census.source, 0, c, -1};
  };
  // New cubes of the target, in cell order (a census has no order of its own).
  std::set<Cell> fresh;
  std::size_t outside = 0;
  for (const Cell& c : census.cells) {
    if (!state_.target().contains(c)) {
      if (offTarget_.emplace(c, told(c)).second) {
        ++counters_.notInTarget;
        ++outside;
      }
    } else if (!state_.isAssembled(c) && held_.count(c) == 0) {
      fresh.insert(c);
    }
  }
  // Those connected to the ground through known cubes and each other join the state at once.
  const std::set<Cell> reached = reachedFromSeeds(fresh, [&](Cell c) {
    if (c.z == 0) return true;
    for (const Cell& d : kFaceOffsets) {
      if (state_.isAssembled(c + d)) return true;
    }
    return false;
  });
  std::vector<Cell> connected(reached.begin(), reached.end());
  std::size_t held = 0;
  for (const Cell& c : fresh) {
    if (reached.count(c) != 0) continue;
    held_.emplace(c, told(c));
    ++counters_.unsupported;
    ++held;
  }
  const std::size_t added = connected.size();
  addAll(std::move(connected));
  releaseHeld();
  detail_ = fmt::format(
      "census {}: {} cubes, {} new, {} held (touching nothing known), {} outside "
      "the target",
      census.source, census.cells.size(), added, held, outside);
}

std::optional<ChangeOutcome> PlannerNode::onTargetChange(const TargetChange& change) {
  if (change.kind != TargetKind::kRequest) return std::nullopt;
  advanceClock(change.utime);
  const std::string source = change.source.empty() ? "(unnamed target)" : change.source;
  ChangeOutcome outcome = tryTargetChange(change.cells, source);
  if (outcome.accepted) {
    ++changesAccepted_;
    ++targetVersion_;
    needsPlan_ = true;
    detail_ = fmt::format("target changed to {} ({} cubes)", source, state_.target().size());
    // Cubes are where they are: held ones that left the target are outside it now, and cells
    // reported outside the old target may be part of the new one.
    moveHeldOffTarget();
    for (auto it = offTarget_.begin(); it != offTarget_.end();) {
      if (!state_.target().contains(it->first)) {
        ++it;
        continue;
      }
      const auto [cell, report] = *it;
      it = offTarget_.erase(it);
      applyCube(cell, report);
    }
    releaseHeld();
  } else {
    ++changesRefused_;
    detail_ = fmt::format("target change to {} refused: {}", source, outcome.reason);
  }
  changes_.push_back(outcome);
  return outcome;
}

ChangeOutcome PlannerNode::onRates(const RateUpdate& update) {
  advanceClock(update.utime);
  ChangeOutcome outcome{state_.assembled().size(), now_, "rates", update.rates.name, false, ""};
  for (std::size_t k = 0; k < 3; ++k) {
    const double e = update.rates.expected[k];
    if (!(std::isfinite(e) && e > 0)) {
      outcome.reason = fmt::format("rates \"{}\": E{} = {}: expected a positive number of seconds",
                                   update.rates.name, k + 1, e);
      break;
    }
  }
  if (outcome.reason.empty()) {
    planner_.setRates(update.rates);
    outcome.accepted = true;
    ++changesAccepted_;
    needsPlan_ = true;
    detail_ =
        fmt::format("rates changed to {} ({:g}/{:g}/{:g} s)", update.rates.name,
                    update.rates.expected[0], update.rates.expected[1], update.rates.expected[2]);
  } else {
    ++changesRefused_;
    detail_ = "rate update refused: " + outcome.reason;
  }
  changes_.push_back(outcome);
  return outcome;
}

void PlannerNode::onUndecodable(std::string_view channel, std::string_view error) {
  ++counters_.undecodable;
  detail_ = fmt::format("undecodable message on {}: {}; ignored", channel, error);
}

bool PlannerNode::onFault(const FaultEvent& fault) {
  const auto unfilledTarget = [this](Cell c) {
    return state_.target().contains(c) && !state_.isAssembled(c);
  };
  switch (fault.kind) {
    case FaultKind::kRobotStalled:
    case FaultKind::kRobotAbandoned: {
      advanceClock(fault.utime);
      blocked_.insert(fault.cell);
      if (!unfilledTarget(fault.cell)) {
        detail_ = fmt::format("{} stalled at {}, not an unfilled target cell", fault.source,
                              toString(fault.cell));
        return true;
      }
      needsPlan_ = true;
      detail_ = fmt::format("{} stalled at {}: not promoted while it stands there", fault.source,
                            toString(fault.cell));
      if (fault.kind == FaultKind::kRobotAbandoned && abandonCell(fault.cell)) {
        detail_ = fmt::format("{} stays at {} for good: {} target cells unbuildable so far",
                              fault.source, toString(fault.cell), unbuildable_.size());
      }
      return true;
    }
    case FaultKind::kRobotRecovered:
      advanceClock(fault.utime);
      if (blocked_.erase(fault.cell) != 0 && unfilledTarget(fault.cell)) needsPlan_ = true;
      detail_ = fmt::format("{} removed from {}", fault.source, toString(fault.cell));
      return true;
    default:
      return false;
  }
}

bool PlannerNode::abandonCell(Cell cell) {
  // What is left: the target without `cell`, and of it what still reaches the ground through
  // target cells (a cube resting only on the cell, or on cells above it, can never be built).
  std::set<Cell> keep(state_.target().cells().begin(), state_.target().cells().end());
  keep.erase(cell);
  const std::set<Cell> reached = reachedFromSeeds(keep, [](Cell c) { return c.z == 0; });
  std::vector<Cell> dropped{cell};
  for (const Cell& c : keep) {
    if (reached.count(c) == 0) dropped.push_back(c);
  }
  const std::string base = unbuildable_.empty() ? state_.target().source() : abandonBase_;
  const std::string source =
      fmt::format("{} less {} unbuildable", base, unbuildable_.size() + dropped.size());
  // The dropped cells can never be filled (a robot stands in one, the rest are out of the
  // target and unsupported): they are no longer outstanding.
  const std::vector<Cell> outstandingBefore = outstanding_;
  std::erase_if(outstanding_, [&](Cell c) {
    return std::find(dropped.begin(), dropped.end(), c) != dropped.end();
  });
  ChangeOutcome outcome{state_.assembled().size(), now_, "target", source, false, ""};
  if (reached.empty()) {
    outcome.reason = "no target cell would be left";
  } else {
    outcome = tryTargetChange({reached.begin(), reached.end()}, source);
  }
  changes_.push_back(outcome);
  if (!outcome.accepted) {
    outstanding_ = outstandingBefore;
    ++changesRefused_;
    detail_ = fmt::format("giving up {} refused: {}", toString(cell), outcome.reason);
    return false;
  }
  abandonBase_ = base;
  ++changesAccepted_;
  ++targetVersion_;
  needsPlan_ = true;
  unbuildable_.insert(unbuildable_.end(), dropped.begin(), dropped.end());
  moveHeldOffTarget();
  return true;
}

ChangeOutcome PlannerNode::tryTargetChange(std::vector<Cell> cells, const std::string& source) {
  ChangeOutcome outcome{state_.assembled().size(), now_, "target", source, false, ""};
  try {
    const ShapeMap target(std::move(cells), source);
    refuseIfOutstandingUnsafe(target);
    outcome = applyTargetChange(state_, target, seed_, now_);
  } catch (const Error& e) {
    outcome.reason = e.what();
  }
  return outcome;
}

void PlannerNode::moveHeldOffTarget() {
  for (auto it = held_.begin(); it != held_.end();) {
    if (state_.target().contains(it->first)) {
      ++it;
    } else {
      offTarget_.insert(*it);
      it = held_.erase(it);
    }
  }
}

bool PlannerNode::receive(const Message& message) {
  return std::visit(
      [this](const auto& m) {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, PlacementReport>) {
          onPlacement(m);
          return true;
        } else if constexpr (std::is_same_v<T, TargetChange>) {
          return onTargetChange(m).has_value();
        } else if constexpr (std::is_same_v<T, RateUpdate>) {
          onRates(m);
          return true;
        } else if constexpr (std::is_same_v<T, Census>) {
          onCensus(m);
          return true;
        } else if constexpr (std::is_same_v<T, FaultEvent>) {
          return onFault(m);
        } else {
          return false;
        }
      },
      message);
}

void PlannerNode::refuseIfOutstandingUnsafe(const ShapeMap& target) const {
  if (planner_.config().siteSafety != SiteSafety::kJoint || lease_ == 0) return;
  std::vector<Cell> pending;
  for (const Cell& c : outstanding_) {
    if (state_.isAssembled(c)) continue;
    if (!target.contains(c)) {
      throw Error(fmt::format(
          "the outstanding site {} is not in the new target: it may be filled at any time; "
          "retry once it is reported",
          toString(c)));
    }
    pending.push_back(c);
  }
  if (pending.empty()) return;
  AssemblyState next = state_;
  next.setTarget(target);
  const SafetyCertificate cert =
      certifyJointlySafe(next, pending, deriveSeed(seed_, "retarget-outstanding"));
  if (!cert.safe) {
    throw Error(
        fmt::format("the outstanding sites are not safe in the new target ({}); retry "
                    "once they are reported",
                    cert.reason));
  }
}

void PlannerNode::dropOutstanding(Cell cell) {
  const auto it = std::find(outstanding_.begin(), outstanding_.end(), cell);
  if (it != outstanding_.end()) outstanding_.erase(it);
}

void PlannerNode::record(const SiteSet& sites) {
  advanceClock(sites.utime);
  std::vector<Cell> cells;
  if (lease_ == 0) outstanding_.clear();  // sequential: the new set replaces the last
  for (const Candidate& c : sites.sites) {
    cells.push_back(c.cell);
    if (std::find(outstanding_.begin(), outstanding_.end(), c.cell) == outstanding_.end()) {
      outstanding_.push_back(c.cell);
    }
  }
  sitesByEpoch_.push_back(std::move(cells));
  // A stage is a plan with something left to build (as OnlineAssembly counts them); the
  // final "complete" site set only tells reporters to stop.
  if (sites.status != PlanStatus::kComplete) {
    stages_.push_back({static_cast<int>(sites.epoch), sites.utime,
                       static_cast<std::size_t>(std::max(sites.remaining, 0)), sites.samples,
                       sites.failedSamples, sites.candidates, static_cast<int>(sites.sites.size()),
                       sites.estimate, CalibratedEstimate{}});
    if (lease_ == 0 && calibrated_.config().enabled && sites.status == PlanStatus::kOk) {
      stages_.back().calibrated = calibrated_.estimate(
          state_, sites.sites, sites.candidates, planner_.config(), planner_.rates(),
          deriveSeed(deriveSeed(seed_, "calibrated"), static_cast<uint64_t>(sites.epoch)));
    }
  }
  dead_ = sites.status == PlanStatus::kStuck;
  if (dead_) {
    detail_ = fmt::format(
        "dead state: all {} samples got stuck at epoch {}: no assembly sequence from the {} known "
        "cubes",
        sites.samples, sites.epoch, sites.assembled);
  }
  lastSiteSet_ = sites;
  ++nextEpoch_;
  needsPlan_ = false;
}

SiteSet PlannerNode::plan() {
  const int64_t epoch = nextEpoch_;
  const uint64_t seed = stageSeed(seed_, epoch);
  const bool joint = planner_.config().siteSafety == SiteSafety::kJoint;
  // Held cubes are physically there but not in the state: they stay outstanding.
  std::vector<Cell> outstanding;
  if (lease_ > 0) {
    for (const Cell& c : outstanding_) {
      if (!state_.isAssembled(c) && state_.target().contains(c)) outstanding.push_back(c);
    }
  }
  const std::vector<Cell> blocked(blocked_.begin(), blocked_.end());
  const StagePlan plan =
      planner_.plan(state_, seed, joint ? outstanding : std::vector<Cell>{}, blocked);
  SiteSet sites = toSiteSet(plan, epoch, seed, now_, state_, targetVersion_);
  if (joint && plan.status == PlanStatus::kOk) {
    // Renewed: still promoted (their leases run on), and still safe with the new ones. Their
    // configuration is counted with every outstanding site filled (at least 1: each rests on
    // the state or on an earlier one).
    const std::set<Cell> filled(outstanding.begin(), outstanding.end());
    for (const Cell& c : outstanding) {
      if (blocked_.count(c) != 0) continue;  // a robot stands there: its lease runs out
      Candidate renewed;
      renewed.cell = c;
      renewed.configuration = state_.configuration(c);
      for (const Cell& d : kFaceOffsets) renewed.configuration += filled.count(c + d) ? 1 : 0;
      sites.sites.push_back(renewed);
    }
  }
  record(sites);
  return sites;
}

void PlannerNode::adopt(const SiteSet& logged) {
  if (logged.epoch != nextEpoch_) {
    throw Error(
        fmt::format("site set of epoch {}, expected epoch {} next", logged.epoch, nextEpoch_));
  }
  record(logged);
}

PlannerStatus PlannerNode::status() const {
  PlannerStatus s;
  s.utime = now_;
  s.state = state_.complete() ? NodeState::kComplete
            : dead_           ? NodeState::kDead
                              : NodeState::kRunning;
  s.node = name_;
  s.detail = detail_;
  s.lease = lease_;
  s.epoch = nextEpoch_ - 1;
  s.targetVersion = targetVersion_;
  s.target = state_.target().source();
  s.targetCubes = static_cast<int32_t>(state_.target().size());
  s.assembled = static_cast<int32_t>(state_.assembled().size());
  s.remaining = static_cast<int32_t>(state_.remainingCount());
  s.held = static_cast<int32_t>(held_.size());
  s.offTarget = static_cast<int32_t>(offTarget_.size());
  s.planner = planner_.config();
  s.rates = planner_.rates();
  s.seed = seed_;
  s.changesAccepted = changesAccepted_;
  s.changesRefused = changesRefused_;
  s.reports = counters_;
  return s;
}

std::vector<Cell> PlannerNode::heldCells() const { return cellsOf(held_); }

std::vector<Cell> PlannerNode::offTargetCells() const { return cellsOf(offTarget_); }

AssemblyRun PlannerNode::history() const {
  AssemblyRun run;
  run.placements = placements_;
  run.stages = stages_;
  run.changes = changes_;
  run.complete = state_.complete();
  run.stuck = dead_;
  run.totalTime = latestPlacement_;
  run.configurationCounts = configurationCounts_;
  run.finalTarget = state_.target().source();
  run.finalTargetCubes = state_.target().size();
  return run;
}

}  // namespace swarmbuild
