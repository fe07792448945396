#include "apps/commands.hpp"

#include "apps/progress_bar.hpp"
#include "apps/run_directory.hpp"
#include "apps/run_outputs.hpp"
#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "maps/shape_io.hpp"
#include "planner/assembly_state.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "world/arrival_model.hpp"
#include "world/bus/event_log.hpp"
#include "world/online_assembly.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <charconv>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

namespace swarmbuild {

AssemblyState loadState(const PlanningOptions& o) {
  ShapeMap target = loadShape(o.shape);
  if (o.assembled.empty()) return AssemblyState(std::move(target), o.world.world);
  validateForWorld(target, o.world.world);  // the target's error before any of the built cubes'
  const ShapeMap built = loadShape(o.assembled);
  try {
    return AssemblyState(std::move(target), built.cells(), o.world.world);
  } catch (const Error& e) {
    throw Error(fmt::format("--assembled {}: {}", o.assembled, e.what()));
  }
}

namespace {

Json candidateJson(const Candidate& c) {
  return Json{{"x", c.cell.x},        {"y", c.cell.y},    {"z", c.cell.z},
              {"k", c.configuration}, {"count", c.count}, {"mean_cost", c.meanCost()}};
}

// "STEP:VALUE" of a repeatable flag.
std::pair<std::size_t, std::string> parseStepSpec(const std::string& flag,
                                                  const std::string& spec) {
  const std::size_t colon = spec.find(':');
  std::size_t step = 0;
  const char* end = spec.data() + (colon == std::string::npos ? spec.size() : colon);
  const auto [ptr, ec] = std::from_chars(spec.data(), end, step);
  if (colon == std::string::npos || colon == 0 || ec != std::errc() || ptr != end ||
      colon + 1 == spec.size()) {
    throw Error(
        fmt::format("{} \"{}\": expected STEP:VALUE with STEP a placement count "
                    "(e.g. 100:tower.xyz)",
                    flag, spec));
  }
  return {step, spec.substr(colon + 1)};
}

}  // namespace

RunStart startRun(const PlanningOptions& o, const std::string& outDir, std::string_view command,
                  bool quiet) {
  o.planner.validate();
  AttachmentRates rates = AttachmentRates::parse(o.rates);
  AssemblyState state = loadState(o);
  const std::size_t built = state.assembled().size();
  const std::filesystem::path out = openRunDirectory(outDir, command, o.planner.threads);
  std::string label = fmt::format("{} {}", command, state.target().source());
  const std::size_t toPlace = state.target().size() - built;
  // Braced: members made in this order, the log and the bar in place (neither can move).
  return {std::move(rates),
          std::move(state),
          built,
          out,
          EventLogWriter((out / "events.lcm").string()),
          ProgressBar(std::move(label), toPlace, !quiet),
          std::chrono::steady_clock::now()};
}

double RunStart::finish() {
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  bar.finish();
  log.flush();
  return wall;
}

Json transportRunSummary(std::string_view command, const RunStart& start, const TransportRun& run,
                         double wallSeconds) {
  const std::size_t placed = run.placements.size();
  const double total = toSeconds(run.totalTime);
  Json summary;
  summary["swarmbuild"] = SWARMBUILD_VERSION;
  summary["command"] = command;
  summary["shape"] = start.state.target().source();
  summary["world"] = toString(start.state.world());
  summary["cubes"] = start.state.target().size();
  summary["initially_assembled"] = start.initiallyBuilt;
  summary["placed"] = placed;
  summary["complete"] = run.complete;
  summary["stop_reason"] = toString(run.stopReason);
  summary["total_time"] = total;
  summary["time_per_cube"] = placed > 0 ? total / static_cast<double>(placed) : 0.0;
  summary["wall_seconds"] = wallSeconds;
  summary["speedup"] = wallSeconds > 0 ? total / wallSeconds : 0.0;
  addProcessUsage(summary);
  summary["dead_states"] = run.deadStates;
  summary["dead_at_step"] = run.deadAt ? Json(*run.deadAt) : Json(nullptr);
  summary["dead_witness"] = run.deadWitness;
  summary["final_state_live"] = run.finalLive;
  summary["invalid_placements"] = run.invalidPlacements;
  summary["messages_sent"] = run.messagesSent;
  summary["messages_lost"] = run.messagesLost;
  summary["messages_duplicated"] = run.messagesDuplicated;
  summary["plans"] = run.plans;
  summary["plan_time_ms"] = distributionJson(run.planMillis);
  summary["reports"] = countersJson(run.counters);
  return summary;
}

int runAssemble(const AssembleOptions& options) {
  const PlanningOptions& o = options.planning;
  o.planner.validate();
  const AttachmentRates rates = AttachmentRates::parse(o.rates);
  AssemblyState state = loadState(o);
  const std::size_t initiallyBuilt = state.assembled().size();
  const std::string shapeName = state.target().source();
  const std::size_t cubes = state.target().size();

  std::vector<ScheduledChange> changes;
  for (const std::string& spec : options.retargets) {
    auto [step, map] = parseStepSpec("--retarget", spec);
    changes.push_back({step, loadShape(map), std::nullopt});
  }
  for (const std::string& spec : options.rateChanges) {
    auto [step, text] = parseStepSpec("--rates-at", spec);
    changes.push_back({step, std::nullopt, AttachmentRates::parse(text)});
  }

  const std::filesystem::path out = openRunDirectory(options.out, "assemble", o.planner.threads);
  // The run's LCM traffic, as a planner node and its reporter would have exchanged it.
  EventLogWriter log((out / "events.lcm").string());
  GillespieArrivals arrivals;
  OnlineAssembly assembly(std::move(state), SamplingPlanner(o.planner, rates), rates, arrivals,
                          o.seed);
  assembly.setCalibratedEstimate(options.calibrated);
  for (ScheduledChange& c : changes) assembly.schedule(std::move(c));

  ProgressBar bar("assembling " + shapeName, cubes - initiallyBuilt, !options.quiet);
  AssemblyWatch watch;
  watch.onMessage = [&log](SimTime t, const Message& m) { log.write(t, m); };
  watch.onProgress = [&bar, initiallyBuilt](std::size_t built) {
    bar.update(built - initiallyBuilt);
  };
  watch.startCensusSource = o.assembled;
  const auto wallStart = std::chrono::steady_clock::now();
  const AssemblyRun run = assembly.run(watch);
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  bar.finish();
  log.flush();

  for (const ChangeOutcome& c : run.changes) {
    if (!c.accepted) {
      std::fprintf(stderr, "swarmbuild: after %zu placements the new target %s was refused: %s\n",
                   c.atPlacement, c.what.c_str(), c.reason.c_str());
    }
  }

  const RunDescription description{
      "assemble",     shapeName,
      initiallyBuilt, 0,
      o.planner,      rates,
      o.seed,         o.assembled,
      wall,           {"placements.csv", "stages.csv", "summary.json", "events.lcm"},
      o.world.world};
  writeFile(out / "placements.csv", placementsCsv(run));
  writeFile(out / "stages.csv", stagesCsv(run));
  Json summary = summaryJson(description, run);
  summary["preset"] = toString(o.preset.preset);
  writeFile(out / "summary.json", summary.dump(2) + "\n");

  fmt::print(
      "swarmbuild assemble: {} ({} cubes), S={} N={} {}, rates {} ({:g}/{:g}/{:g} s), "
      "seed {}\n",
      shapeName, cubes, o.planner.samples, o.planner.sites, toString(o.planner.heuristic),
      rates.name, rates.expected[0], rates.expected[1], rates.expected[2], o.seed);
  printRunSummary(description, run);
  fmt::print("outputs: {}/{{placements.csv,stages.csv,summary.json,events.lcm}} ({} events)\n",
             out.string(), log.events());
  if (run.stuck) {
    std::fprintf(stderr,
                 "swarmbuild: dead state: the planner found no assembly sequence after "
                 "%zu placements\n",
                 run.placements.size());
    return 3;
  }
  return 0;
}

int runPlan(const PlanningOptions& o) {
  o.planner.validate();
  const AttachmentRates rates = AttachmentRates::parse(o.rates);
  const AssemblyState state = loadState(o);
  const SamplingPlanner planner(o.planner, rates);
  const StagePlan plan = planner.plan(state, stageSeed(o.seed, 0));
  Json out;
  out["shape"] = state.target().source();
  out["cubes"] = state.target().size();
  out["assembled"] = state.assembled().size();
  out["remaining"] = state.remainingCount();
  out["world"] = toString(state.world());
  out["status"] = toString(plan.status);
  out["samples"] = o.planner.samples;
  out["failed_samples"] = plan.failedSamples;
  out["sites_requested"] = o.planner.sites;
  out["heuristic"] = toString(o.planner.heuristic);
  out["site_safety"] = toString(o.planner.siteSafety);
  out["preset"] = toString(o.preset.preset);
  out["unsafe_candidates"] = plan.unsafeCandidates;
  out["withdrawn_sites"] = plan.withdrawnSites;
  out["rates"] = ratesJson(rates);
  out["seed"] = o.seed;
  Json candidates = Json::array();
  for (const Candidate& c : plan.candidates) candidates.push_back(candidateJson(c));
  Json sites = Json::array();
  for (const Candidate& c : plan.sites) sites.push_back(candidateJson(c));
  out["candidates"] = candidates;
  out["sites"] = sites;
  out["estimate"] = estimateJson(plan.estimate);
  fmt::print("{}\n", out.dump(2));
  return 0;
}

int runCheck(const std::string& shape, bool json, uint64_t seed, LatticeWorld world) {
  const ShapeMap map = loadShape(shape);
  const AssemblyState state(map, world);
  const GridLayout& layout = state.layout();
  // Enclosed cavities: empty cells of the box that no module from outside can reach (in the
  // planar world, empty cells of the plane shut in within it).
  std::vector<uint8_t> reachable;
  computeReachable(layout, state.states().data(), reachable, world);
  std::size_t enclosed = 0;
  for (int32_t i = 0; i < layout.size(); ++i) {
    const bool counted = world != LatticeWorld::kPlanar || layout.cell(i).z == 0;
    if (counted && layout.inBox(layout.cell(i)) && state.states()[i] == CellState::kEmpty &&
        !reachable[i]) {
      ++enclosed;
    }
  }
  std::size_t groundCubes = 0;
  int top = 0;
  for (const Cell& c : map.cells()) {
    groundCubes += c.z == 0 ? 1 : 0;
    top = std::max(top, c.z);
  }
  constexpr int kAttempts = 8;
  const auto sequence = findCompletion(state, deriveSeed(seed, "check"), kAttempts);
  // The distinct first placements found by 40 samples: how much parallelism the start offers.
  const SamplingPlanner planner({40, 4, SiteHeuristic::kQuickest}, AttachmentRates::experimental());
  const StagePlan first = planner.plan(state, deriveSeed(seed, "check-first"));
  const Eigen::Vector3i lo = map.bounds().min(), hi = map.bounds().max();

  if (json) {
    Json out;
    out["shape"] = map.source();
    out["cubes"] = map.size();
    out["world"] = toString(world);
    out["bounds"] = {{"min", {lo.x(), lo.y(), lo.z()}}, {"max", {hi.x(), hi.y(), hi.z()}}};
    out["layers"] = top + 1;
    out["ground_cubes"] = groundCubes;
    out["connected_to_ground"] = true;
    out["enclosed_empty_cells"] = enclosed;
    out["assembly_sequence_found"] = sequence.has_value();
    out["first_stage_candidates"] = first.candidates.size();
    out["admissible"] = sequence.has_value();
    fmt::print("{}\n", out.dump(2));
  } else {
    fmt::print("shape: {}\n", map.source());
    fmt::print("cubes: {}\n", map.size());
    fmt::print("world: {}\n", toString(world));
    fmt::print("bounds: ({},{},{}) to ({},{},{}), {} layers\n", lo.x(), lo.y(), lo.z(), hi.x(),
               hi.y(), hi.z(), top + 1);
    fmt::print("on the ground: {} cubes; every cube connected to the ground: yes\n", groundCubes);
    fmt::print("enclosed empty cells (unreachable from outside when complete): {}\n", enclosed);
    fmt::print("assembly sequence (Algorithm 1, up to {} runs): {}\n", kAttempts,
               sequence ? "found" : "NOT FOUND");
    fmt::print("first-stage candidate sites (40 samples): {}\n", first.candidates.size());
    fmt::print("admissible: {}\n", sequence ? "yes" : "no");
  }
  return sequence ? 0 : 1;
}

int runShapes(bool json) {
  Json list = Json::array();
  for (const BuiltinShape& s : builtinShapes()) {
    const ShapeMap map = loadBuiltinShape(s);
    if (json) {
      list.push_back({{"name", s.name}, {"cubes", map.size()}, {"description", s.description}});
    } else {
      fmt::print("{:<12} {:>6} cubes  {}\n", s.name, map.size(), s.description);
    }
  }
  if (json) fmt::print("{}\n", list.dump(2));
  return 0;
}

}  // namespace swarmbuild
