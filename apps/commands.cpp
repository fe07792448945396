#include "apps/commands.hpp"

#include "apps/progress_bar.hpp"
#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "maps/shape_io.hpp"
#include "planner/assembly_state.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "world/arrival_model.hpp"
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
namespace {

using Json = nlohmann::ordered_json;

// Exact decimal seconds of a simulated time ("12.000250").
std::string formatTime(SimTime t) {
  return fmt::format("{}{}.{:06}", t < 0 ? "-" : "", std::abs(t) / kMicrosPerSecond,
                     std::abs(t) % kMicrosPerSecond);
}

AssemblyState loadState(const PlanningOptions& o) {
  ShapeMap target = loadShape(o.shape);
  if (o.assembled.empty()) return AssemblyState(std::move(target));
  const ShapeMap built = loadShape(o.assembled);
  try {
    return AssemblyState(std::move(target), built.cells());
  } catch (const Error& e) {
    throw Error(fmt::format("--assembled {}: {}", o.assembled, e.what()));
  }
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

Json ratesJson(const AttachmentRates& r) {
  return Json{
      {"name", r.name}, {"E1", r.expected[0]}, {"E2", r.expected[1]}, {"E3", r.expected[2]}};
}

Json estimateJson(const TimeEstimate& e) {
  if (!e.valid) return nullptr;
  return Json{{"expected", e.expected},
              {"normal_low", e.normalLow},
              {"normal_high", e.normalHigh},
              {"gamma_low", e.gammaLow},
              {"gamma_high", e.gammaHigh}};
}

Json candidateJson(const Candidate& c) {
  return Json{{"x", c.cell.x},        {"y", c.cell.y},    {"z", c.cell.z},
              {"k", c.configuration}, {"count", c.count}, {"mean_cost", c.meanCost()}};
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw Error(fmt::format("{}: cannot write the file", path.string()));
}

std::string placementsCsv(const AssemblyRun& run) {
  std::string s = "step,t,x,y,z,k,stage\n";
  for (const PlacementRecord& p : run.placements) {
    s += fmt::format("{},{},{},{},{},{},{}\n", p.step, formatTime(p.t), p.cell.x, p.cell.y,
                     p.cell.z, p.configuration, p.stage);
  }
  return s;
}

std::string stagesCsv(const AssemblyRun& run) {
  std::string s =
      "stage,t,remaining,samples,failed_samples,sites_found,sites_chosen,estimate,normal_low,"
      "normal_high,gamma_low,gamma_high\n";
  for (const StageRecord& r : run.stages) {
    const TimeEstimate& e = r.estimate;
    s += fmt::format("{},{},{},{},{},{},{},", r.stage, formatTime(r.t), r.remaining, r.samples,
                     r.failedSamples, r.sitesFound, r.sitesChosen);
    s += e.valid ? fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g}\n", e.expected, e.normalLow,
                               e.normalHigh, e.gammaLow, e.gammaHigh)
                 : ",,,,\n";
  }
  return s;
}

}  // namespace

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

  const std::filesystem::path out(options.out);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    throw Error(fmt::format("--out {}: cannot create the directory ({})", options.out,
                            ec ? ec.message() : "not a directory"));
  }

  GillespieArrivals arrivals;
  OnlineAssembly assembly(std::move(state), SamplingPlanner(o.planner, rates), rates, arrivals,
                          o.seed);
  for (ScheduledChange& c : changes) assembly.schedule(std::move(c));

  ProgressBar bar("assembling " + shapeName, cubes - initiallyBuilt, !options.quiet);
  const auto wallStart = std::chrono::steady_clock::now();
  const AssemblyRun run = assembly.run(
      [&](const AssemblyState& s) { bar.update(s.assembled().size() - initiallyBuilt); });
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  bar.finish();

  for (const ChangeOutcome& c : run.changes) {
    if (!c.accepted) {
      std::fprintf(stderr, "swarmbuild: after %zu placements the new target %s was refused: %s\n",
                   c.atPlacement, c.what.c_str(), c.reason.c_str());
    }
  }

  const std::size_t placed = run.placements.size();
  const double total = toSeconds(run.totalTime);
  const EstimateCoverage coverage = measureCoverage(run);
  int failedSamples = 0;
  for (const StageRecord& s : run.stages) failedSamples += s.failedSamples;

  Json summary;
  summary["swarmbuild"] = SWARMBUILD_VERSION;
  summary["command"] = "assemble";
  summary["shape"] = shapeName;
  summary["cubes"] = run.finalTargetCubes;
  summary["initially_assembled"] = initiallyBuilt;
  summary["placed"] = placed;
  summary["complete"] = run.complete;
  summary["dead_state"] = run.stuck;
  summary["total_time"] = total;
  summary["time_per_cube"] = placed > 0 ? total / static_cast<double>(placed) : 0.0;
  summary["samples"] = o.planner.samples;
  summary["sites"] = o.planner.sites;
  summary["heuristic"] = toString(o.planner.heuristic);
  summary["rates"] = ratesJson(rates);
  summary["seed"] = o.seed;
  summary["assembled_map"] = o.assembled.empty() ? Json(nullptr) : Json(o.assembled);
  summary["stages"] = run.stages.size();
  summary["samples_drawn"] = static_cast<int64_t>(run.stages.size()) * o.planner.samples;
  summary["failed_samples"] = failedSamples;
  summary["configuration_counts"] = {{"k1", run.configurationCounts[0]},
                                     {"k2", run.configurationCounts[1]},
                                     {"k3", run.configurationCounts[2]}};
  summary["first_estimate"] =
      run.stages.empty() ? Json(nullptr) : estimateJson(run.stages.front().estimate);
  summary["estimate_coverage"] = {{"stages", coverage.stages},
                                  {"normal", coverage.normal},
                                  {"gamma", coverage.gamma},
                                  {"mean_relative_error", coverage.meanRelativeError}};
  Json changesJson = Json::array();
  for (const ChangeOutcome& c : run.changes) {
    changesJson.push_back({{"after_placements", c.atPlacement},
                           {"t", toSeconds(c.t)},
                           {"kind", c.kind},
                           {"what", c.what},
                           {"accepted", c.accepted},
                           {"reason", c.reason}});
  }
  summary["changes"] = changesJson;
  summary["final_target"] = run.finalTarget;
  summary["wall_seconds"] = wall;
  summary["outputs"] = {"placements.csv", "stages.csv", "summary.json"};

  writeFile(out / "placements.csv", placementsCsv(run));
  writeFile(out / "stages.csv", stagesCsv(run));
  writeFile(out / "summary.json", summary.dump(2) + "\n");

  fmt::print(
      "swarmbuild assemble: {} ({} cubes), S={} N={} {}, rates {} ({:g}/{:g}/{:g} s), "
      "seed {}\n",
      shapeName, cubes, o.planner.samples, o.planner.sites, toString(o.planner.heuristic),
      rates.name, rates.expected[0], rates.expected[1], rates.expected[2], o.seed);
  fmt::print(
      "{}: {} of {} cubes placed in {:.1f} s simulated ({:.3f} s per cube), {} stages, "
      "{:.2f} s wall\n",
      run.complete ? "complete" : "INCOMPLETE", initiallyBuilt + placed, run.finalTargetCubes,
      total, placed > 0 ? total / static_cast<double>(placed) : 0.0, run.stages.size(), wall);
  if (!run.stages.empty() && run.stages.front().estimate.valid) {
    const TimeEstimate& e = run.stages.front().estimate;
    fmt::print(
        "first-stage estimate: {:.1f} s (95% sampling {:.1f}-{:.1f}, arrivals {:.1f}-{:.1f}); "
        "truth inside the arrival interval at {:.0f}% of stages\n",
        e.expected, e.normalLow, e.normalHigh, e.gammaLow, e.gammaHigh, 100 * coverage.gamma);
  }
  fmt::print("outputs: {}/{{placements.csv,stages.csv,summary.json}}\n", out.string());
  if (run.stuck) {
    std::fprintf(stderr,
                 "swarmbuild: dead state: the planner found no assembly sequence after "
                 "%zu placements\n",
                 placed);
    return 3;
  }
  return 0;
}

int runPlan(const PlanningOptions& o) {
  o.planner.validate();
  const AttachmentRates rates = AttachmentRates::parse(o.rates);
  const AssemblyState state = loadState(o);
  const SamplingPlanner planner(o.planner, rates);
  const StagePlan plan = planner.plan(state, deriveSeed(deriveSeed(o.seed, "stage"), 0));
  Json out;
  out["shape"] = state.target().source();
  out["cubes"] = state.target().size();
  out["assembled"] = state.assembled().size();
  out["remaining"] = state.remainingCount();
  out["status"] = plan.status == PlanStatus::kOk         ? "ok"
                  : plan.status == PlanStatus::kComplete ? "complete"
                                                         : "stuck";
  out["samples"] = o.planner.samples;
  out["failed_samples"] = plan.failedSamples;
  out["sites_requested"] = o.planner.sites;
  out["heuristic"] = toString(o.planner.heuristic);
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

int runCheck(const std::string& shape, bool json, uint64_t seed) {
  const ShapeMap map = loadShape(shape);
  const AssemblyState state(map);
  const GridLayout& layout = state.layout();
  // Enclosed cavities: empty cells of the box that no module from outside can reach.
  std::vector<uint8_t> reachable;
  computeReachable(layout, state.states().data(), reachable);
  std::size_t enclosed = 0;
  for (int32_t i = 0; i < layout.size(); ++i) {
    if (state.states()[i] == CellState::kEmpty && !reachable[i]) ++enclosed;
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
