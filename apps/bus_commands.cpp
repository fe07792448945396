// The commands on the message bus: `planner` (the central planner as a service), `report` (the
// paper's arrival process as a reporter) and `replay` (a run rebuilt from its event log). The
// wall clock appears here only: idle timeouts, republication and wall_seconds.
#include "apps/commands.hpp"
#include "apps/run_outputs.hpp"
#include "maps/error.hpp"
#include "maps/shape_io.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/gillespie_reporter.hpp"
#include "world/bus/log_replay.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/planner_node.hpp"
#include "world/bus/planner_service.hpp"

#include <fmt/format.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <sstream>

namespace swarmbuild {
namespace {

using Clock = std::chrono::steady_clock;

// How long one wait for a message lasts: how quickly a signal or an idle timeout is noticed.
constexpr int kPollMilliseconds = 50;

volatile std::sig_atomic_t gStopRequested = 0;

extern "C" void requestStop(int) { gStopRequested = 1; }

// SIGINT and SIGTERM end the loop cleanly (final status, outputs), not the process.
void installStopHandlers() {
  struct sigaction action {};
  action.sa_handler = requestStop;
  sigemptyset(&action.sa_mask);
  action.sa_flags = 0;  // no SA_RESTART: a wait for messages returns early
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
}

double secondsSince(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

std::string countersLine(const ReportCounters& c, int32_t held) {
  // "reports: R received, A applied; then every other counter, H held".
  std::string line = "reports:";
  int n = 0;
  ReportCounters::forEachCounter(c, [&](std::string_view, int64_t value, std::string_view words) {
    line += fmt::format("{} {} {}", n == 0 ? "" : n == 2 ? ";" : ",", value, words);
    ++n;
  });
  return line + fmt::format(", {} held", held);
}

Json cellsJson(const std::vector<Cell>& cells) {
  Json list = Json::array();
  for (const Cell& c : cells) list.push_back({c.x, c.y, c.z});
  return list;
}

// The cubes a planner knows, as a shape map: for --census or --assembled of a later run.
std::string assembledXyz(const PlannerNode& node) {
  std::ostringstream text;
  writeXyz(ShapeMap(node.state().assembled(), "assembled"), text);
  return text.str();
}

// placements.csv, stages.csv, assembled.xyz and summary.json of a planner (live or replayed).
void writePlannerOutputs(const std::filesystem::path& out, RunDescription description,
                         const PlannerNode& node, Json extra) {
  const AssemblyRun run = node.history();
  description.outputs = {"placements.csv", "stages.csv", "summary.json", "assembled.xyz"};
  if (description.command == "planner") description.outputs.push_back("events.lcm");
  Json summary = summaryJson(description, run);
  summary["node"] = node.name();
  summary["lease"] = toSeconds(node.lease());
  summary["epochs"] = node.nextEpoch();
  summary["reports"] = countersJson(node.counters());
  summary["conflicts"] = Json::array();
  for (const PlacementRecord& p : node.conflicts()) {
    summary["conflicts"].push_back(
        {{"t", toSeconds(p.t)}, {"x", p.cell.x}, {"y", p.cell.y}, {"z", p.cell.z}});
  }
  summary["held"] = cellsJson(node.heldCells());
  summary["off_target"] = cellsJson(node.offTargetCells());
  for (auto& [key, value] : extra.items()) summary[key] = value;
  writeFile(out / "placements.csv", placementsCsv(run));
  writeFile(out / "stages.csv", stagesCsv(run));
  writeFile(out / "assembled.xyz", assembledXyz(node));
  writeFile(out / "summary.json", summary.dump(2) + "\n");
}

RunDescription describeNode(const std::string& command, const std::string& shape,
                            std::size_t initiallyBuilt, const AttachmentRates& rates,
                            const std::string& startCensus, const PlannerNode& node) {
  RunDescription d;
  d.command = command;
  d.shape = shape;
  d.initiallyBuilt = initiallyBuilt;
  d.censusCubes = static_cast<std::size_t>(node.counters().censusCubes);
  d.planner = node.planner().config();
  d.rates = rates;
  d.seed = node.seed();
  d.assembledMap = startCensus;
  d.world = node.state().world();
  return d;
}

}  // namespace

int runPlanner(const PlannerOptions& options) {
  const PlanningOptions& o = options.planning;
  validateFields(options);

  // The node: fresh, or rebuilt from the log of an earlier one.
  std::unique_ptr<PlannerNode> node;
  std::vector<LoggedEvent> earlier;
  std::string shape, startCensus;
  std::size_t initiallyBuilt = 0;
  AttachmentRates startRates;
  if (!options.resume.empty()) {
    EventLogContents contents = readEventLog(options.resume, TruncatedTail::kDrop);
    if (contents.droppedTailBytes > 0) {
      std::fprintf(stderr,
                   "swarmbuild: --resume %s: ignoring an incomplete last event (%zu bytes): the "
                   "earlier planner stopped while writing it\n",
                   options.resume.c_str(), contents.droppedTailBytes);
    }
    ReplayOptions replay;
    replay.threads = o.planner.threads;
    LogReplay restored = replayLog(contents.events, options.resume, replay);
    node = std::move(restored.node);
    earlier = std::move(contents.events);
    shape = restored.initialTarget;
    startCensus = restored.startCensusSource;
    initiallyBuilt = restored.initiallyAssembled;
    startRates = restored.initialRates;
  } else {
    o.planner.validate();
    startRates = AttachmentRates::parse(o.rates);
    AssemblyState state = loadState(o);
    shape = state.target().source();
    startCensus = o.assembled;
    initiallyBuilt = state.assembled().size();
    node = std::make_unique<PlannerNode>(options.node.name, std::move(state),
                                         SamplingPlanner(o.planner, startRates), o.seed);
    node->setLease(fromSeconds(options.node.leaseSeconds));
  }
  std::optional<ShapeMap> census;
  if (!options.census.empty()) census = loadShape(options.census);

  MessageBus bus(options.lcmUrl, options.queue);
  createOutputDirectory(options.out);
  const std::filesystem::path out(options.out);
  // A resumed log starts with the earlier events, so that it alone rebuilds the whole run
  // (the earlier log may be this very file: it was read whole above).
  EventLogWriter log((out / "events.lcm").string());
  for (const LoggedEvent& e : earlier) log.write(e.timestamp, e.channel, e.data);
  PlannerService service(*node, bus, &log);
  if (!options.quiet) {
    fmt::print(
        "swarmbuild planner: {} on {}: {} ({} cubes, {} built), S={} N={} {}, seed {}, {}{}\n",
        node->name(), options.lcmUrl.empty() ? "LCM's default URL" : options.lcmUrl,
        node->state().target().source(), node->state().target().size(),
        node->state().assembled().size(), node->planner().config().samples,
        node->planner().config().sites, toString(node->planner().config().heuristic), node->seed(),
        node->lease() == 0 ? std::string("sequential protocol (no lease)")
                           : fmt::format("lease {:g} s", toSeconds(node->lease())),
        options.resume.empty()
            ? ""
            : fmt::format("; resumed from {} at epoch {}", options.resume, node->nextEpoch()));
    std::fflush(stdout);
  }
  if (options.resume.empty()) {
    service.announceStart(startCensus);
  } else {
    service.publishStatus(fmt::format("resumed from {}: epoch {}, {} cubes known", options.resume,
                                      node->nextEpoch(), node->state().assembled().size()));
  }
  if (census) service.inject(Census{node->now(), options.census, census->cells()});
  // Plans epoch 0 (or whatever changed before a resume); else sends the last site set again.
  if (!service.update()) service.republish();

  installStopHandlers();
  const Clock::time_point wallStart = Clock::now();
  Clock::time_point lastInput = wallStart, lastPublish = wallStart;
  std::string stopReason;
  bool idle = false;
  while (true) {
    if (gStopRequested != 0) {
      stopReason = "stopped by a signal";
      break;
    }
    if (options.untilComplete && (node->state().complete() || node->dead())) break;
    if (bus.handle(kPollMilliseconds)) {
      bus.drain();
      lastInput = Clock::now();
      if (service.update()) lastPublish = lastInput;
      continue;
    }
    if (secondsSince(lastPublish) >= options.republish) {
      service.republish();
      lastPublish = Clock::now();
    }
    if (options.maxIdle > 0 && secondsSince(lastInput) >= options.maxIdle) {
      stopReason = fmt::format("no message for {:g} s (--max-idle)", options.maxIdle);
      idle = true;
      break;
    }
  }
  service.finish(stopReason);
  const double wall = secondsSince(wallStart);

  RunDescription description =
      describeNode("planner", shape, initiallyBuilt, startRates, startCensus, *node);
  description.wallSeconds = wall;
  writePlannerOutputs(
      out, description, *node,
      Json{{"lcm_url", options.lcmUrl},
           {"resumed_from", options.resume.empty() ? Json(nullptr) : Json(options.resume)},
           {"stop", stopReason.empty() ? "until complete" : stopReason},
           {"log_events", log.events()}});
  if (!options.quiet) {
    if (!stopReason.empty()) fmt::print("swarmbuild planner: {}\n", stopReason);
    printRunSummary(description, node->history());
    fmt::print("{}\n", countersLine(node->counters(), node->status().held));
    fmt::print(
        "outputs: {}/{{placements.csv,stages.csv,summary.json,assembled.xyz,events.lcm}} ({} "
        "events)\n",
        out.string(), log.events());
  }
  if (node->dead()) {
    std::fprintf(stderr, "swarmbuild: planner: %s\n", node->status().detail.c_str());
    return 3;
  }
  return options.untilComplete && idle ? 1 : 0;
}

int runReport(const ReportOptions& options) {
  validateFields(options);
  const AttachmentRates rates = AttachmentRates::parse(options.rates);
  if (options.name.empty()) throw Error("--name \"\": expected a reporter name");
  MessageBus bus(options.lcmUrl, options.queue);
  ReporterService service(GillespieReporter(options.name, rates, options.seed), bus, options.lag);
  if (!options.quiet) {
    fmt::print("swarmbuild report: {} on {}, rates {}, seed {}: answering site sets{}\n",
               options.name, options.lcmUrl.empty() ? "LCM's default URL" : options.lcmUrl,
               rates.name, options.seed,
               options.lag == 0 ? "" : fmt::format(" from a cache {} behind", options.lag));
    std::fflush(stdout);
  }
  installStopHandlers();
  Clock::time_point lastInput = Clock::now();
  std::string stopReason;
  while (!service.finished()) {
    if (gStopRequested != 0) {
      stopReason = "stopped by a signal";
      break;
    }
    if (bus.handle(kPollMilliseconds)) {
      bus.drain();
      service.update();
      lastInput = Clock::now();
      continue;
    }
    if (options.maxIdle > 0 && secondsSince(lastInput) >= options.maxIdle) {
      stopReason = fmt::format("no message for {:g} s (--max-idle)", options.maxIdle);
      break;
    }
  }
  if (!options.quiet) {
    fmt::print(
        "swarmbuild report: {}: {} placements reported{}, {} sent again; {}\n", options.name,
        service.reports(),
        options.lag == 0
            ? ""
            : fmt::format(" ({} on a site set older than the newest)", service.staleReports()),
        service.resent(),
        service.finished() ? fmt::format("the planner said {}", toString(*service.finalStatus()))
                           : stopReason);
  }
  if (service.undecodable() > 0) {
    std::fprintf(stderr, "swarmbuild: report: %lld site sets could not be decoded\n",
                 static_cast<long long>(service.undecodable()));
  }
  if (!service.finished()) return stopReason == "stopped by a signal" ? 0 : 1;
  return service.finalStatus() == PlanStatus::kStuck ? 3 : 0;
}

int runReplay(const ReplayCommandOptions& options) {
  ReplayOptions replay;
  replay.check = options.check;
  replay.threads = options.threads;
  if (options.until) {
    if (!(*options.until >= 0) || *options.until > 1e12) {
      throw Error(
          fmt::format("--until {}: expected a simulated time in seconds, >= 0", *options.until));
    }
    replay.until = fromSeconds(*options.until);
  }
  if (!options.out.empty()) createOutputDirectory(options.out);
  const LogReplay r = replayLogFile(options.log, replay);
  const PlannerNode& node = *r.node;
  const AssemblyRun run = node.history();
  const RunDescription description = describeNode("replay", r.initialTarget, r.initiallyAssembled,
                                                  r.initialRates, r.startCensusSource, node);
  fmt::print(
      "swarmbuild replay: {}: {} events; planner \"{}\": {} ({} cubes), S={} N={} {}, rates {} "
      "({:g}/{:g}/{:g} s), seed {}\n",
      options.log, r.events, node.name(), r.initialTarget, node.state().target().size(),
      description.planner.samples, description.planner.sites,
      toString(description.planner.heuristic), r.initialRates.name, r.initialRates.expected[0],
      r.initialRates.expected[1], r.initialRates.expected[2], node.seed());
  if (r.stoppedAtUntil) {
    fmt::print("until {} s simulated: {} cubes known, epoch {}\n", formatTime(*replay.until),
               node.state().assembled().size(), node.nextEpoch() - 1);
  }
  printRunSummary(description, run);
  fmt::print("{}\n", countersLine(node.counters(), node.status().held));
  for (std::size_t i = 0; i < node.conflicts().size() && i < 5; ++i) {
    const PlacementRecord& p = node.conflicts()[i];
    fmt::print("conflict: {} at {} s\n", toString(p.cell), formatTime(p.t));
  }
  if (node.dead()) fmt::print("dead state: {}\n", node.status().detail);
  if (r.robots.robots() > 0) {
    fmt::print("robots: {} robots, {} states, {} routes, {} route ends, {} inconsistencies\n",
               r.robots.robots(), r.robots.states(), r.robots.routes(), r.robots.ends(),
               r.robots.problems().size());
  }
  if (!options.out.empty()) {
    writePlannerOutputs(
        options.out, description, node,
        Json{{"log", options.log},
             {"events", r.events},
             {"until", replay.until ? Json(toSeconds(*replay.until)) : Json(nullptr)},
             {"check", options.check ? Json{{"site_sets", r.checkedSiteSets},
                                            {"statuses", r.checkedStatuses},
                                            {"differences", r.mismatches.size()}}
                                     : Json(nullptr)}});
    fmt::print("outputs: {}/{{placements.csv,stages.csv,summary.json,assembled.xyz}}\n",
               options.out);
  }
  if (!options.check) return 0;
  if (const auto& problems = r.robots.problems(); !problems.empty()) {
    for (std::size_t i = 0; i < problems.size() && i < 5; ++i) {
      std::fprintf(stderr, "swarmbuild: replay --check: robot traffic: %s\n", problems[i].c_str());
    }
    std::fprintf(stderr, "swarmbuild: replay --check: %zu inconsistencies in the robot traffic\n",
                 problems.size());
    return 1;
  }
  if (r.mismatches.empty()) {
    fmt::print("check: {} site sets and {} statuses reproduced exactly\n", r.checkedSiteSets,
               r.checkedStatuses);
    return 0;
  }
  constexpr std::size_t kShown = 5;
  for (std::size_t i = 0; i < r.mismatches.size() && i < kShown; ++i) {
    std::fprintf(stderr, "swarmbuild: replay --check: %s\n", r.mismatches[i].c_str());
  }
  std::fprintf(stderr,
               "swarmbuild: replay --check: %zu of %lld site sets and statuses were not "
               "reproduced%s\n",
               r.mismatches.size(), static_cast<long long>(r.checkedSiteSets + r.checkedStatuses),
               r.mismatches.size() > kShown ? " (the first 5 are shown)" : "");
  return 1;
}

}  // namespace swarmbuild
