#include "world/bus/log_replay.hpp"

#include "maps/error.hpp"
#include "world/bus/message_codec.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <utility>
#include <variant>

namespace swarmbuild {
namespace {

bool isInputChannel(std::string_view channel) {
  return channel == channels::kPlacement || channel == channels::kTarget ||
         channel == channels::kRates || channel == channels::kCensus || channel == channels::kFault;
}

bool isPlannerChannel(std::string_view channel) {
  return isInputChannel(channel) || channel == channels::kSites || channel == channels::kStatus;
}

std::string where(const std::string& logName, const LoggedEvent& e) {
  return fmt::format("{}: event {} (byte {}, {})", logName, e.eventNumber, e.offset, e.channel);
}

template <class T>
T decodeAs(const std::string& logName, const LoggedEvent& e) {
  try {
    return std::get<T>(decodeMessage(e.channel, e.data));
  } catch (const Error& x) {
    throw Error(fmt::format("{}: {}", where(logName, e), x.what()));
  }
}

// Collects "field: logged X, re-planned Y" for every field that differs.
class Differences {
 public:
  template <class T>
  void compare(const std::string& field, const T& logged, const T& mine) {
    if (logged == mine) return;
    if constexpr (std::is_floating_point_v<T>) {
      items_.push_back(fmt::format("{}: logged {:.17g}, replayed {:.17g}", field, logged, mine));
    } else if constexpr (std::is_same_v<T, Cell>) {
      items_.push_back(
          fmt::format("{}: logged {}, replayed {}", field, toString(logged), toString(mine)));
    } else {
      items_.push_back(fmt::format("{}: logged {}, replayed {}", field, logged, mine));
    }
  }
  bool empty() const { return items_.empty(); }
  std::string join() const {
    std::string s;
    for (const std::string& item : items_) s += (s.empty() ? "" : "; ") + item;
    return s;
  }

 private:
  std::vector<std::string> items_;
};

void compareEstimate(Differences& d, const TimeEstimate& logged, const TimeEstimate& mine) {
  d.compare("estimate.valid", logged.valid, mine.valid);
  d.compare("estimate.expected", logged.expected, mine.expected);
  d.compare("estimate.normal_low", logged.normalLow, mine.normalLow);
  d.compare("estimate.normal_high", logged.normalHigh, mine.normalHigh);
  d.compare("estimate.gamma_low", logged.gammaLow, mine.gammaLow);
  d.compare("estimate.gamma_high", logged.gammaHigh, mine.gammaHigh);
}

std::string compareSiteSets(const SiteSet& logged, const SiteSet& mine) {
  Differences d;
  d.compare("utime", logged.utime, mine.utime);
  d.compare("seed", logged.seed, mine.seed);
  d.compare("target_version", logged.targetVersion, mine.targetVersion);
  d.compare("assembled", logged.assembled, mine.assembled);
  d.compare("remaining", logged.remaining, mine.remaining);
  d.compare("status", std::string(toString(logged.status)), std::string(toString(mine.status)));
  d.compare("samples", logged.samples, mine.samples);
  d.compare("failed_samples", logged.failedSamples, mine.failedSamples);
  d.compare("candidates", logged.candidates, mine.candidates);
  d.compare("num_sites", logged.sites.size(), mine.sites.size());
  for (std::size_t i = 0; i < std::min(logged.sites.size(), mine.sites.size()); ++i) {
    const Candidate& a = logged.sites[i];
    const Candidate& b = mine.sites[i];
    const std::string site = fmt::format("site {}.", i);
    d.compare(site + "cell", a.cell, b.cell);
    d.compare(site + "configuration", a.configuration, b.configuration);
    d.compare(site + "count", a.count, b.count);
    d.compare(site + "total_cost", a.totalCost, b.totalCost);
    d.compare(site + "total_cost_squared", a.totalCostSquared, b.totalCostSquared);
  }
  compareEstimate(d, logged.estimate, mine.estimate);
  return d.join();
}

std::string compareStatuses(const PlannerStatus& logged, const PlannerStatus& mine) {
  Differences d;
  if (logged.state != NodeState::kStarting && logged.state != NodeState::kStopped) {
    d.compare("state", std::string(toString(logged.state)), std::string(toString(mine.state)));
  }
  d.compare("utime", logged.utime, mine.utime);
  d.compare("epoch", logged.epoch, mine.epoch);
  d.compare("target_version", logged.targetVersion, mine.targetVersion);
  d.compare("target_cubes", logged.targetCubes, mine.targetCubes);
  d.compare("assembled", logged.assembled, mine.assembled);
  d.compare("remaining", logged.remaining, mine.remaining);
  d.compare("held", logged.held, mine.held);
  d.compare("off_target", logged.offTarget, mine.offTarget);
  d.compare("changes_accepted", logged.changesAccepted, mine.changesAccepted);
  d.compare("changes_refused", logged.changesRefused, mine.changesRefused);
  d.compare("node", logged.node, mine.node);
  d.compare("target", logged.target, mine.target);
  d.compare("samples", logged.planner.samples, mine.planner.samples);
  d.compare("sites", logged.planner.sites, mine.planner.sites);
  d.compare("heuristic", std::string(toString(logged.planner.heuristic)),
            std::string(toString(mine.planner.heuristic)));
  d.compare("site_safety", std::string(toString(logged.planner.siteSafety)),
            std::string(toString(mine.planner.siteSafety)));
  d.compare("rates", logged.rates.name, mine.rates.name);
  for (std::size_t k = 0; k < 3; ++k) {
    d.compare(fmt::format("expected[{}]", k), logged.rates.expected[k], mine.rates.expected[k]);
  }
  d.compare("seed", logged.seed, mine.seed);
  d.compare("lease", logged.lease, mine.lease);
  const ReportCounters& a = logged.reports;
  const ReportCounters& b = mine.reports;
  std::vector<int64_t> replayed;
  ReportCounters::forEachCounter(b, [&](std::string_view, const int64_t& value, std::string_view) {
    replayed.push_back(value);
  });
  std::size_t i = 0;
  ReportCounters::forEachCounter(
      a, [&](std::string_view name, const int64_t& value, std::string_view) {
        d.compare(fmt::format("reports.{}", name), value, replayed[i++]);
      });
  return d.join();
}

}  // namespace

LogReplay replayLog(const std::vector<LoggedEvent>& events, const std::string& logName,
                    const ReplayOptions& options) {
  LogReplay out;
  std::size_t i = 0;

  // --- The start records: status (starting), target in force, start census. ---
  std::optional<PlannerStatus> start;
  LatticeWorld world = LatticeWorld::k3d;  // unless a world record before the start says not
  for (; i < events.size() && !start; ++i) {
    const LoggedEvent& e = events[i];
    if (e.channel == channels::kWorld) {
      world = decodeAs<WorldRecord>(logName, e).world;
    } else if (e.channel == channels::kStatus) {
      PlannerStatus status = decodeAs<PlannerStatus>(logName, e);
      if (status.state != NodeState::kStarting) {
        throw Error(
            fmt::format("{}: a planner status ({}) before the planner's start record: was "
                        "the recording started after the planner?",
                        where(logName, e), toString(status.state)));
      }
      start = std::move(status);
    } else if (isPlannerChannel(e.channel)) {
      throw Error(
          fmt::format("{}: comes before the planner's start records (a status with state "
                      "starting, the target and the start census): was the recording "
                      "started after the planner?",
                      where(logName, e)));
    } else {
      ++out.ignored;
    }
  }
  if (!start) {
    throw Error(fmt::format("{}: no planner start record (a status with state starting on {}){}",
                            logName, channels::kStatus,
                            events.empty() ? ": the log is empty" : ""));
  }
  const auto next = [&](std::string_view channel, std::string_view what) -> const LoggedEvent& {
    for (; i < events.size(); ++i) {
      if (events[i].channel == channel) return events[i++];
      if (isPlannerChannel(events[i].channel)) {
        throw Error(fmt::format("{}: expected the {} on {} after the start status",
                                where(logName, events[i]), what, channel));
      }
      ++out.ignored;
    }
    throw Error(fmt::format("{}: the log ends before the {} (on {})", logName, what, channel));
  };
  const LoggedEvent& targetEvent = next(channels::kTarget, "target in force");
  const TargetChange targetMessage = decodeAs<TargetChange>(logName, targetEvent);
  if (targetMessage.kind != TargetKind::kInForce || targetMessage.version != 0) {
    throw Error(fmt::format("{}: expected the target in force (version 0) of the start records",
                            where(logName, targetEvent)));
  }
  const LoggedEvent& censusEvent = next(channels::kCensus, "start census");
  const Census census = decodeAs<Census>(logName, censusEvent);

  std::optional<AssemblyState> state;
  try {
    ShapeMap target(targetMessage.cells, targetMessage.source);
    validateAdmissible(target);
    state.emplace(std::move(target), census.cells, world);
  } catch (const Error& e) {
    throw Error(fmt::format("{}: the start target and census are not a planner's start: {}",
                            where(logName, censusEvent), e.what()));
  }
  PlannerConfig config = start->planner;
  config.threads = options.threads;
  for (std::size_t k = 0; k < 3; ++k) {
    const double e = start->rates.expected[k];
    if (!(std::isfinite(e) && e > 0)) {
      throw Error(fmt::format("{}: start status: E{} = {}: expected a positive number of seconds",
                              logName, k + 1, e));
    }
  }
  try {
    config.validate();
  } catch (const Error& e) {
    throw Error(fmt::format("{}: start status: {}", logName, e.what()));
  }
  out.startCensusSource = census.source;
  out.initiallyAssembled = census.cells.size();
  out.initialRates = start->rates;
  out.initialTarget = targetMessage.source;
  out.node = std::make_unique<PlannerNode>(start->node, std::move(*state),
                                           SamplingPlanner(config, start->rates), start->seed);
  out.node->setLease(start->lease);
  PlannerNode& node = *out.node;

  // --- Everything after: inputs in order, planner outputs adopted or checked. ---
  if (!std::is_sorted(options.stops.begin(), options.stops.end()) ||
      (!options.stops.empty() && !options.onStop)) {
    throw Error("replay: the stops must be in time order, with a function to call at each");
  }
  std::size_t stop = 0;  // the next of options.stops
  std::vector<uint8_t> lastSiteSetBytes;
  // A live node publishes the status of a new plan just before its site set: that status is
  // compared once the site set has been replayed.
  std::optional<std::pair<PlannerStatus, std::string>> pendingStatus;
  const auto checkStatus = [&](const PlannerStatus& logged, const std::string& at) {
    ++out.checkedStatuses;
    // A node told the time by a clock (PlannerNode::tick) stamps its status with it; the clock
    // never goes back, so a status from before the node's time is still caught.
    node.tick(logged.utime);
    const std::string diff = compareStatuses(logged, node.status());
    if (!diff.empty()) out.mismatches.push_back(fmt::format("{}: status: {}", at, diff));
  };
  for (; i < events.size(); ++i) {
    const LoggedEvent& e = events[i];
    if (!isPlannerChannel(e.channel)) {
      ++out.ignored;  // robot states, faults, other programs' channels
      if ((e.channel == channels::kRobotState || e.channel == channels::kRobotRoute) &&
          !(options.until && e.timestamp > *options.until)) {
        try {
          out.robots.take(decodeMessage(e.channel, e.data), where(logName, e));
        } catch (const Error& x) {
          throw Error(fmt::format("{}: {}", where(logName, e), x.what()));
        }
      }
      continue;
    }
    std::optional<Message> message;
    std::string error;
    try {
      message = decodeMessage(e.channel, e.data);
    } catch (const Error& x) {
      error = x.what();
    }
    const SimTime t = message ? std::max(node.now(), utimeOf(*message)) : node.now();
    while (stop < options.stops.size() && t > options.stops[stop]) {
      options.onStop(options.stops[stop++], node);
    }
    if (options.until && t > *options.until) {
      out.stoppedAtUntil = true;
      break;
    }
    if (isInputChannel(e.channel)) {
      if (!message) {
        node.onUndecodable(e.channel, error);
        ++out.inputs;
      } else if (node.receive(*message)) {
        ++out.inputs;
      } else {
        ++out.ignored;  // a target announcement
      }
      continue;
    }
    if (!message) throw Error(fmt::format("{}: {}", where(logName, e), error));
    if (e.channel == channels::kSites) {
      const auto& logged = std::get<SiteSet>(*message);
      if (node.lastSiteSet() && logged.epoch == node.lastSiteSet()->epoch &&
          e.data == lastSiteSetBytes) {
        ++out.republished;
        continue;
      }
      ++out.siteSets;
      if (logged.epoch != node.nextEpoch()) {
        throw Error(
            fmt::format("{}: site set of epoch {}, expected epoch {} (events missing from "
                        "the log, or two planners on one bus?)",
                        where(logName, e), logged.epoch, node.nextEpoch()));
      }
      if (options.check) {
        // The log says when the node planned (a plan may come from a clock, not an input).
        node.tick(logged.utime);
        const SiteSet mine = node.plan();
        ++out.checkedSiteSets;
        const std::string diff = compareSiteSets(logged, mine);
        if (!diff.empty()) {
          out.mismatches.push_back(
              fmt::format("{}: site set of epoch {}: {}", where(logName, e), logged.epoch, diff));
        }
      } else {
        node.adopt(logged);
      }
      lastSiteSetBytes = e.data;
      if (pendingStatus && pendingStatus->first.epoch == logged.epoch) {
        checkStatus(pendingStatus->first, pendingStatus->second);
        pendingStatus.reset();
      }
    } else {
      const auto& logged = std::get<PlannerStatus>(*message);
      ++out.statuses;
      if (logged.state == NodeState::kStarting) {
        throw Error(fmt::format("{}: a second planner start in one log (one log, one run)",
                                where(logName, e)));
      }
      if (options.check) {
        if (pendingStatus) {
          out.mismatches.push_back(fmt::format("{}: status: no site set of epoch {} after it",
                                               pendingStatus->second, pendingStatus->first.epoch));
          pendingStatus.reset();
        }
        if (logged.epoch == node.nextEpoch()) {
          pendingStatus.emplace(logged, where(logName, e));
        } else {
          checkStatus(logged, where(logName, e));
        }
      }
      out.lastStatus = logged;
    }
  }
  if (pendingStatus && !out.stoppedAtUntil) {
    out.mismatches.push_back(fmt::format("{}: status: no site set of epoch {} after it",
                                         pendingStatus->second, pendingStatus->first.epoch));
  }
  while (stop < options.stops.size()) options.onStop(options.stops[stop++], node);
  // The robots' cells are checked to the log's end (or --until), past their last messages.
  if (out.stoppedAtUntil) {
    out.robots.finish(*options.until);
  } else if (!events.empty()) {
    out.robots.finish(events.back().timestamp);
  }
  out.events = static_cast<int64_t>(i);
  out.end = node.now();
  return out;
}

LogReplay replayLogFile(const std::string& path, const ReplayOptions& options) {
  return replayLog(readEventLog(path).events, path, options);
}

}  // namespace swarmbuild
