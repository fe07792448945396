// swarmbuild: the command-line program. The only place that knows every library.
#include "apps/commands.hpp"
#include "maps/error.hpp"

#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <exception>
#include <string>

namespace {

using swarmbuild::PlanningOptions;

void addPlanningFlags(CLI::App& cmd, PlanningOptions& o) {
  cmd.add_option("--shape", o.shape,
                 "Target shape map: a file (.xyz .txt .csv .layers .vox "
                 ".binvox) or a built-in name (see `swarmbuild shapes`)")
      ->capture_default_str();
  cmd.add_option("--assembled", o.assembled,
                 "Shape map of the cubes already built (a subset of the target)");
  cmd.add_option("--samples,-S", o.planner.samples, "Algorithm 1 runs per stage (S)")
      ->capture_default_str();
  cmd.add_option("--sites,-N", o.planner.sites, "Promotion sites chosen per stage (N)")
      ->capture_default_str();
  cmd.add_option_function<std::string>(
         "--heuristic",
         [&o](const std::string& v) { o.planner.heuristic = swarmbuild::parseSiteHeuristic(v); },
         "Site selection: quickest, most or random")
      ->default_str("quickest");
  cmd.add_option_function<std::string>(
         "--site-safety",
         [&o](const std::string& v) { o.planner.siteSafety = swarmbuild::parseSiteSafety(v); },
         "joint: the sites and every outstanding site are safe together, in any subset and "
         "order; none: the paper, each site safe on its own")
      ->default_str("joint");
  cmd.add_option("--rates", o.rates,
                 "Expected attachment times by configuration k=1,2,3: experimental, case1, "
                 "case2, case3 or E1,E2,E3 in seconds")
      ->capture_default_str();
  cmd.add_option("--seed", o.seed, "Master seed of the run")->capture_default_str();
  cmd.add_option("--threads", o.planner.threads,
                 "Sampling threads (0: one per core); results do not depend on it")
      ->capture_default_str();
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "swarmbuild: on-line assembly planning for stochastic and swarm construction "
      "(Tolley & Lipson, IJRR 2011)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "swarmbuild " SWARMBUILD_VERSION);

  swarmbuild::AssembleOptions assemble;
  CLI::App* assembleCmd = app.add_subcommand(
      "assemble", "Run an on-line assembly under the paper's stochastic arrival model");
  addPlanningFlags(*assembleCmd, assemble.planning);
  assembleCmd->add_option("--out", assemble.out, "Output directory")->capture_default_str();
  assembleCmd->add_option("--retarget", assemble.retargets,
                          "Change the target after STEP placements: STEP:MAP (repeatable)");
  assembleCmd->add_option("--rates-at", assemble.rateChanges,
                          "Change the rates after STEP placements: STEP:RATES (repeatable)");
  assembleCmd->add_flag("--quiet,-q", assemble.quiet, "No progress bar");

  swarmbuild::AsyncOptions async;
  CLI::App* asyncCmd = app.add_subcommand(
      "async",
      "Many uncoordinated depositors on lossy, delayed links: the asynchronous protocol of "
      "joint site safety (no motion)");
  addPlanningFlags(*asyncCmd, async.planning);
  {
    swarmbuild::AsyncConfig& c = async.config;
    asyncCmd->add_option("--robots,-R", c.robots, "Depositors")->capture_default_str();
    asyncCmd->add_option("--trip-time", c.tripSeconds, "Mean seconds between a robot's visits")
        ->capture_default_str();
    asyncCmd->add_option("--lease", c.leaseSeconds, "Lease of a published site, seconds")
        ->capture_default_str();
    asyncCmd->add_option("--message-delay", c.messageDelay, "Mean one-way delay, seconds")
        ->capture_default_str();
    asyncCmd->add_option("--message-loss", c.messageLoss, "Probability a message is lost")
        ->capture_default_str();
    asyncCmd
        ->add_option("--duplication", c.duplication,
                     "Probability a delivered message arrives twice")
        ->capture_default_str();
    asyncCmd->add_option("--retry", c.retrySeconds, "Seconds between re-sent deposit reports")
        ->capture_default_str();
    asyncCmd
        ->add_option("--republish", c.republishSeconds,
                     "Seconds between re-sent site sets when nothing is reported")
        ->capture_default_str();
    asyncCmd
        ->add_option("--robot-failure-rate", c.robotFailureRate,
                     "Failures per robot-hour (a failed robot vanishes with its cube)")
        ->capture_default_str();
    asyncCmd
        ->add_option("--replace-after", c.replaceAfterSeconds,
                     "Seconds until a failed robot is replaced; negative: never")
        ->capture_default_str();
    asyncCmd->add_option("--max-time", c.maxSeconds, "Simulated time limit, seconds")
        ->capture_default_str();
  }
  asyncCmd->add_option("--out", async.out, "Output directory")->capture_default_str();
  asyncCmd->add_flag("--quiet,-q", async.quiet, "No progress bar");

  swarmbuild::SwarmOptions swarm;
  CLI::App* swarmCmd = app.add_subcommand(
      "swarm",
      "Climbing robots carry cubes from depots along OMPL routes, read promotion sites from the "
      "structure's caches and deposit them; reports and site sets go over LCM");
  addPlanningFlags(*swarmCmd, swarm.planning);
  {
    swarmbuild::SwarmConfig& c = swarm.config;
    swarmCmd->add_option("--robots,-R", c.robots, "Robots at the start")->capture_default_str();
    swarmCmd
        ->add_option("--depots", c.depots,
                     "Cube depots on the work area's rim; 0: max(4, robots / 25)")
        ->capture_default_str();
    swarmCmd
        ->add_option("--cache-radius", c.cacheRadius,
                     "Sites each cube's cache holds: within this many cells; -1: all")
        ->capture_default_str();
    swarmCmd->add_option("--lease", c.leaseSeconds, "Lease of a published site, seconds")
        ->capture_default_str();
    swarmCmd
        ->add_option("--message-delay", c.messageDelay,
                     "Mean delay of a site set to each cache, seconds")
        ->capture_default_str();
    swarmCmd
        ->add_option("--message-loss", c.messageLoss, "Probability that a cache misses a site set")
        ->capture_default_str();
    swarmCmd
        ->add_option("--report-delay", c.reportDelay,
                     "Mean delay of a deposit report or acknowledgement, seconds")
        ->capture_default_str();
    swarmCmd
        ->add_option("--report-loss", c.reportLoss,
                     "Probability that a report or acknowledgement is lost")
        ->capture_default_str();
    swarmCmd->add_option("--retry", c.retrySeconds, "Seconds between re-sent reports")
        ->capture_default_str();
    swarmCmd
        ->add_option("--patience", c.patienceSeconds,
                     "Seconds a robot waits for another in its way before re-planning")
        ->capture_default_str();
    swarmCmd
        ->add_option("--trip-patience", c.tripPatienceSeconds,
                     "Seconds without a deposit before a robot takes its cube back to a depot")
        ->capture_default_str();
    swarmCmd
        ->add_option("--backoff", c.backoffSeconds,
                     "Mean seconds a robot back from a fruitless trip waits in the depot")
        ->capture_default_str();
    swarmCmd->add_option("--robot-failure-rate", c.robotFailureRate, "Failures per robot-hour")
        ->capture_default_str();
    swarmCmd
        ->add_option_function<std::string>(
            "--failure-mode",
            [&c](const std::string& v) { c.failureMode = swarmbuild::parseFailureMode(v); },
            "stall (stays as an obstacle, its cube lost) or vanish")
        ->default_str("stall");
    swarmCmd
        ->add_option("--replace-after", c.replaceAfterSeconds,
                     "Seconds until a failed robot is replaced from a depot; negative: never")
        ->capture_default_str();
    swarmCmd
        ->add_option("--margin", c.margin,
                     "Work area: cells around the footprint; -1: max(3, ceil(sqrt(robots) / 2))")
        ->capture_default_str();
    swarmCmd->add_option("--max-time", c.maxSeconds, "Simulated time limit, seconds")
        ->capture_default_str();
    swarmCmd
        ->add_option("--controller", c.controller,
                     "Robot behaviour: nearest (the nearest site it knows of) or oldest (the site "
                     "it has known longest and still believes open)")
        ->capture_default_str();
  }
  swarmCmd->add_option("--out", swarm.out, "Output directory")->capture_default_str();
  swarmCmd->add_flag("--quiet,-q", swarm.quiet, "No progress bar");

  PlanningOptions plan;
  CLI::App* planCmd = app.add_subcommand(
      "plan",
      "Plan one stage and print the candidates, the promoted sites and the estimate "
      "as JSON");
  addPlanningFlags(*planCmd, plan);

  std::string checkShape = "hand";
  bool checkJson = false;
  uint64_t checkSeed = 1;
  CLI::App* checkCmd = app.add_subcommand("check", "Report whether a shape map is admissible");
  checkCmd->add_option("--shape", checkShape, "Shape map: a file or a built-in name")
      ->capture_default_str();
  checkCmd->add_flag("--json", checkJson, "Print the report as JSON");
  checkCmd->add_option("--seed", checkSeed, "Seed of the trial assemblies")->capture_default_str();

  swarmbuild::PlannerOptions planner;
  CLI::App* plannerCmd = app.add_subcommand(
      "planner",
      "The central planner as a service on an LCM bus: takes placement reports, publishes "
      "promotion sites, logs everything to OUT/events.lcm");
  addPlanningFlags(*plannerCmd, planner.planning);
  CLI::Option* censusOpt = plannerCmd->add_option(
      "--census", planner.census,
      "Shape map of the cubes present at the start, as found (cubes outside the target or not "
      "yet connected are recorded, not refused)");
  CLI::Option* resumeOpt = plannerCmd->add_option(
      "--resume", planner.resume,
      "Event log of an earlier planner: resume exactly where it stopped (its target, "
      "configuration, state, counters and epoch)");
  for (const char* flag :
       {"--shape", "--assembled", "--samples", "--sites", "--heuristic", "--rates", "--seed"}) {
    resumeOpt->excludes(plannerCmd->get_option(flag));
  }
  resumeOpt->excludes(censusOpt);
  CLI::Option* leaseOpt =
      plannerCmd
          ->add_option("--lease", planner.lease,
                       "Lease of a published site, seconds. 0: the paper's sequential protocol "
                       "(each site set replaces the last); positive: sites stay outstanding until "
                       "reported built, and new sites are safe together with them (DESIGN.md "
                       "section 3)")
          ->capture_default_str();
  resumeOpt->excludes(leaseOpt);
  plannerCmd->add_option("--lcm-url", planner.lcmUrl,
                         "LCM URL: memq://, or udpm://239.255.76.67:7667?ttl=0&recv_buf_size="
                         "4194304 between processes (\"\": LCM's default)");
  plannerCmd->add_option("--name", planner.name, "The planner's name in its status messages")
      ->capture_default_str();
  plannerCmd->add_option("--out", planner.out, "Output directory (events.lcm, summary.json, ...)")
      ->capture_default_str();
  plannerCmd->add_flag("--until-complete", planner.untilComplete,
                       "Exit when the target is complete (or the state is dead)");
  plannerCmd
      ->add_option("--max-idle", planner.maxIdle,
                   "Exit after this many wall-clock seconds without a message (0: never)")
      ->capture_default_str();
  plannerCmd
      ->add_option("--republish", planner.republish,
                   "Publish the latest site set again after this many idle wall-clock "
                   "seconds")
      ->capture_default_str();
  plannerCmd->add_option("--queue", planner.queue, "Messages held per subscription")
      ->capture_default_str();
  plannerCmd->add_flag("--quiet,-q", planner.quiet, "Print nothing but errors");

  swarmbuild::ReportOptions report;
  CLI::App* reportCmd = app.add_subcommand(
      "report",
      "A reporter for tests and demos: answers each site set on the bus with one placement, "
      "drawn by the paper's arrival process (Gillespie) in simulated time");
  reportCmd->add_option("--lcm-url", report.lcmUrl, "LCM URL (as for `planner`)");
  reportCmd->add_option("--name", report.name, "Reporter name, unique on the bus")
      ->capture_default_str();
  reportCmd
      ->add_option("--rates", report.rates,
                   "The environment's true expected attachment times (as for `assemble`)")
      ->capture_default_str();
  reportCmd->add_option("--seed", report.seed, "Seed of the arrivals (as for `assemble`)")
      ->capture_default_str();
  reportCmd
      ->add_option("--max-idle", report.maxIdle,
                   "Exit after this many wall-clock seconds without a message (0: never)")
      ->capture_default_str();
  reportCmd->add_option("--queue", report.queue, "Messages held per subscription")
      ->capture_default_str();
  reportCmd
      ->add_option("--lag", report.lag,
                   "Site sets its cache lags behind: on each newer set it acts on the one this "
                   "many sets older (a robot reading a lagging cache); 0: the newest")
      ->capture_default_str();
  reportCmd->add_flag("--quiet,-q", report.quiet, "Print nothing but errors");

  swarmbuild::ReplayCommandOptions replay;
  CLI::App* replayCmd = app.add_subcommand(
      "replay",
      "Rebuild a run from its event log (events.lcm): check every placement against the rules "
      "and the target, print the run's summary; --check re-plans every site set");
  replayCmd->add_option("log", replay.log, "The event log (LCM format)")->required();
  replayCmd->add_flag("--check", replay.check,
                      "Re-run the planner on the logged placements and confirm that every "
                      "logged site set and status is reproduced exactly");
  replayCmd->add_option_function<double>(
      "--until", [&replay](double t) { replay.until = t; }, "Stop at this simulated time, seconds");
  replayCmd->add_option("--out", replay.out,
                        "Write placements.csv, stages.csv, summary.json and assembled.xyz here");
  replayCmd
      ->add_option("--threads", replay.threads, "Sampling threads for --check (0: one per core)")
      ->capture_default_str();

  bool shapesJson = false;
  CLI::App* shapesCmd = app.add_subcommand("shapes", "List the built-in shapes");
  shapesCmd->add_flag("--json", shapesJson, "Print the list as JSON");

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    std::fprintf(stderr, "swarmbuild: error: %s (see --help)\n", e.what());
    return 2;
  } catch (const swarmbuild::Error& e) {
    std::fprintf(stderr, "swarmbuild: error: %s\n", e.what());
    return 2;
  }

  try {
    if (*assembleCmd) return swarmbuild::runAssemble(assemble);
    if (*planCmd) return swarmbuild::runPlan(plan);
    if (*asyncCmd) return swarmbuild::runAsync(async);
    if (*swarmCmd) return swarmbuild::runSwarmCommand(swarm);
    if (*checkCmd) return swarmbuild::runCheck(checkShape, checkJson, checkSeed);
    if (*shapesCmd) return swarmbuild::runShapes(shapesJson);
    if (*plannerCmd) return swarmbuild::runPlanner(planner);
    if (*reportCmd) return swarmbuild::runReport(report);
    if (*replayCmd) return swarmbuild::runReplay(replay);
  } catch (const swarmbuild::Error& e) {
    std::fprintf(stderr, "swarmbuild: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmbuild: internal error: %s\n", e.what());
    return 70;
  }
  return 2;
}
