// `swarmbuild fluidic`: the planner's sites as sinks in the simulated tank, with its outputs.
#include "apps/fluidic_command.hpp"

#include "apps/config_flags.hpp"
#include "apps/run_outputs.hpp"
#include "world/bus/event_log.hpp"

#include <fmt/format.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

namespace swarmbuild {

namespace {

std::string capturesCsv(const tank::FluidicRun& run) {
  std::string s = "step,t,x,y,z,k,module,site_epoch,open_for,sinks_open\n";
  for (std::size_t i = 0; i < run.captures.size(); ++i) {
    const tank::FluidicCapture& c = run.captures[i];
    s += fmt::format("{},{},{},{},{},{},{},{},{:.6f},{}\n", i + 1, formatTime(c.t), c.cell.x,
                     c.cell.y, c.cell.z, c.configuration, c.module, c.siteEpoch, c.openFor,
                     c.sinksOpen);
  }
  return s;
}

// The in-situ rate estimate of configuration k: events / exposure (censored exponential MLE),
// its mean and the mean's standard error, mean / sqrt(events).
Json attractionJson(const tank::InSituAttraction& a) {
  Json j;
  j["events"] = a.events;
  j["exposure"] = a.exposure;
  if (a.events > 0) {
    const double mean = a.exposure / a.events;
    j["mean"] = mean;
    j["standard_error"] = mean / std::sqrt(static_cast<double>(a.events));
    j["rate"] = a.events / a.exposure;
  } else {
    j["mean"] = nullptr;
    j["standard_error"] = nullptr;
    j["rate"] = nullptr;
  }
  return j;
}

}  // namespace

int runFluidicCommand(const FluidicOptions& options) {
  PlanningOptions o = options.planning;
  o.world.world = LatticeWorld::kPlanar;
  options.config.validate();
  o.planner.validate();
  // Every refusal before the run directory is opened (the tank's room for the modules too).
  tank::checkFluidicTank(loadState(o), options.config, o.seed);
  RunStart start = startRun(o, options.out, "fluidic", options.quiet);
  const AssemblyState& state = start.state;
  const std::filesystem::path& out = start.out;
  const tank::FluidicRun run = tank::runFluidicAssembly(
      state, SamplingPlanner(o.planner, start.rates), options.config, o.seed,
      [&start](SimTime t, const Message& m) { start.log.write(t, m); },
      [&start](std::size_t assembled) { start.progress(assembled); });
  const double wall = start.finish();

  writeFile(out / "placements.csv", capturesCsv(run));
  writeFile(out / "stages.csv", stagesCsv(run.history));

  const std::size_t placed = run.placements.size();
  const double total = toSeconds(run.totalTime);
  Json summary = transportRunSummary("fluidic", start, run, wall);
  summary["physics_steps"] = run.physicsSteps;
  summary["physics_steps_per_wall_second"] =
      wall > 0 ? static_cast<double>(run.physicsSteps) / wall : 0.0;
  summary["flow_factorisations"] = run.flowFactorisations;
  summary["illegal_captures"] = run.illegalCaptures;
  summary["captures_off_site"] = run.capturesOffSite;
  Json attraction;
  for (std::size_t k = 0; k < 3; ++k) {
    attraction[fmt::format("k{}", k + 1)] = attractionJson(run.attraction[k]);
  }
  summary["in_situ_attraction"] = attraction;
  // How many sinks competed for each capture.
  std::map<int, int> bySinks;
  for (const tank::FluidicCapture& c : run.captures) ++bySinks[c.sinksOpen];
  Json sinks = Json::object();
  double sinksSum = 0;
  for (const auto& [n, count] : bySinks) {
    sinks[std::to_string(n)] = count;
    sinksSum += static_cast<double>(n) * count;
  }
  summary["captures_by_sinks_open"] = sinks;
  summary["mean_sinks_open"] =
      run.captures.empty() ? 0.0 : sinksSum / static_cast<double>(run.captures.size());
  summary["captures_per_site"] =
      sinksSum > 0 ? static_cast<double>(run.captures.size()) / sinksSum : 0.0;
  addPlannerParameters(summary, o.planner, start.rates, o.seed);
  summary["fluidic"] = fieldsJson(options.config);
  summary["outputs"] = {"placements.csv", "stages.csv", "summary.json", "events.lcm"};
  writeFile(out / "summary.json", summary.dump(2) + "\n");

  fmt::print("swarmbuild fluidic: {} ({} cubes), {} modules, {} sites, {}, seed {}\n",
             state.target().source(), state.target().size(), options.config.tank.modules,
             o.planner.sites, toString(o.planner.heuristic), o.seed);
  fmt::print(
      "{}: {} of {} cubes placed in {:.1f} s simulated ({:.2f} s per cube), {} Box2D steps, "
      "{:.2f} s wall ({:.0f}x simulated time)\n",
      toString(run.stopReason), start.initiallyBuilt + placed, state.target().size(), total,
      placed > 0 ? total / static_cast<double>(placed) : 0.0, run.physicsSteps, wall,
      wall > 0 ? total / wall : 0.0);
  fmt::print("illegal captures: {}, dead states: {}\n", run.illegalCaptures, run.deadStates);
  fmt::print("outputs: {}/{{placements.csv,stages.csv,summary.json,events.lcm}}\n", out.string());
  if (run.deadStates > 0) {
    std::fprintf(stderr, "swarmbuild: dead state: %s\n", run.deadWitness.c_str());
    return 3;
  }
  if (run.illegalCaptures > 0 || run.capturesOffSite > 0) {
    std::fprintf(stderr, "swarmbuild: %d captures the rules refused, %d off the promoted sites\n",
                 run.illegalCaptures, run.capturesOffSite);
    return 3;
  }
  return 0;
}

}  // namespace swarmbuild
