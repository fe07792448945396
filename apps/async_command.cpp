// `swarmbuild async`: the asynchronous deposit model (world/async_assembly), with its outputs.
#include "apps/commands.hpp"
#include "apps/config_flags.hpp"
#include "apps/run_outputs.hpp"
#include "maps/error.hpp"
#include "world/async_assembly.hpp"
#include "world/bus/event_log.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <numeric>

namespace swarmbuild {

int runAsync(const AsyncOptions& options) {
  const PlanningOptions& o = options.planning;
  options.config.validate();
  RunStart start = startRun(o, options.out, "async", options.quiet);
  const AttachmentRates& rates = start.rates;
  const AssemblyState& state = start.state;
  const std::size_t initiallyBuilt = start.initiallyBuilt;
  const std::filesystem::path& out = start.out;
  const AsyncRun run = runAsyncAssembly(
      state, SamplingPlanner(o.planner, rates), options.config, o.seed,
      [&start](SimTime t, const Message& m) { start.log.write(t, m); },
      [&start](std::size_t assembled) { start.progress(assembled); });
  const double wall = start.finish();

  writeFile(out / "placements.csv", depositsCsv(run.placements));
  std::string robots = "robot,trips,deposits,give_ups,failed_at\n";
  for (std::size_t r = 0; r < run.robots.size(); ++r) {
    const RobotRecord& rec = run.robots[r];
    robots += fmt::format("{},{},{},{},{}\n", r, rec.trips, rec.deposits, rec.giveUps,
                          rec.failedAt < 0 ? std::string() : formatTime(rec.failedAt));
  }
  writeFile(out / "robots.csv", robots);

  const std::size_t placed = run.placements.size();
  Json summary = transportRunSummary("async", start, run, wall);
  summary["mean_new_sites_per_plan"] = run.meanNewSitesPerPlan;
  summary["mean_published_sites"] = run.meanPublishedSites;
  summary["max_outstanding"] = run.maxOutstanding;
  addPlannerParameters(summary, o.planner, rates, o.seed);
  summary["async"] = fieldsJson(options.config);
  summary["preset"] = toString(o.preset.preset);
  writeFile(out / "summary.json", summary.dump(2) + "\n");

  fmt::print(
      "swarmbuild async: {} ({} cubes), {} robots, site safety {}, loss {:g}, delay {:g} s, "
      "seed {}\n",
      state.target().source(), state.target().size(), options.config.robots,
      toString(o.planner.siteSafety), options.config.messageLoss, options.config.messageDelay,
      o.seed);
  fmt::print("{}: {} of {} cubes placed in {:.1f} s simulated, {} plans, {:.2f} s wall\n",
             toString(run.stopReason), initiallyBuilt + placed, state.target().size(),
             toSeconds(run.totalTime), run.plans, wall);
  fmt::print("dead states: {}{}\n", run.deadStates,
             run.deadWitness.empty() ? "" : " (" + run.deadWitness + ")");
  fmt::print("outputs: {}/{{placements.csv,robots.csv,summary.json,events.lcm}}\n", out.string());
  if (run.deadStates > 0) {
    std::fprintf(stderr, "swarmbuild: dead state after %d placements: %s\n",
                 run.deadAt ? *run.deadAt : static_cast<int>(placed), run.deadWitness.c_str());
    return 3;
  }
  return 0;
}

}  // namespace swarmbuild
