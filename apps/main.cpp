// swarmbuild: the command-line program. The only place that knows every library.
#include "apps/commands.hpp"
#include "apps/config_flags.hpp"
#include "apps/export_command.hpp"
#include "apps/flags_command.hpp"
#include "apps/fluidic_command.hpp"
#include "apps/run_directory.hpp"
#include "apps/tank_command.hpp"
#include "apps/view_command.hpp"
#include "maps/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cstdio>
#include <exception>
#include <string>
#include <utility>
#include <vector>

namespace {

using swarmbuild::PlanningOptions;

void addPlanningFlags(CLI::App& cmd, PlanningOptions& o) { swarmbuild::addFlags(cmd, o); }

// A command that runs a transport model: the planning flags, the model's config, --out, --quiet.
template <class Options>
CLI::App* addRunCommand(CLI::App& app, const char* name, const char* description, Options& o) {
  CLI::App* cmd = app.add_subcommand(name, description);
  addPlanningFlags(*cmd, o.planning);
  swarmbuild::addFlags(*cmd, o.config);
  cmd->add_option("--out", o.out, "Output directory")->capture_default_str();
  cmd->add_flag("--quiet,-q", o.quiet, "No progress bar");
  swarmbuild::addRunDirectoryFlags(*cmd);
  return cmd;
}

// A command that plans in one world only: no --world to choose another, no --preset to imply one.
void removeWorldChoice(CLI::App& cmd) {
  cmd.remove_option(cmd.get_option("--world"));
  cmd.remove_option(cmd.get_option("--preset"));
}

// A command whose flags are those of one options struct.
template <class Options>
CLI::App* addFlagsCommand(CLI::App& app, const char* name, const char* description, Options& o) {
  CLI::App* cmd = app.add_subcommand(name, description);
  swarmbuild::addFlags(*cmd, o);
  return cmd;
}

// A command that reads a run from its event log: the positional RUN, into `o.run`.
template <class Options>
CLI::App* addLogCommand(CLI::App& app, const char* name, const char* description, Options& o) {
  CLI::App* cmd = app.add_subcommand(name, description);
  cmd->add_option("run", o.run, "The run's directory or its events.lcm")->required();
  return cmd;
}

// A user error: its one line on stderr, "swarmbuild: error: WHAT", and exit code 2.
int userError(const std::string& what) {
  std::fprintf(stderr, "swarmbuild: error: %s\n", what.c_str());
  return 2;
}

// The program; main() below only keeps any exception from escaping it.
int runProgram(int argc, char** argv) {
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
  swarmbuild::addFlags(*assembleCmd, assemble.calibrated);
  swarmbuild::addRunDirectoryFlags(*assembleCmd);

  swarmbuild::AsyncOptions async;
  CLI::App* asyncCmd = addRunCommand(
      app, "async",
      "Many uncoordinated depositors on lossy, delayed links: the asynchronous protocol of "
      "joint site safety (no motion)",
      async);
  swarmbuild::SwarmOptions swarm;
  CLI::App* swarmCmd = addRunCommand(
      app, "swarm",
      "Climbing robots carry cubes from depots along OMPL routes, read promotion sites from the "
      "structure's caches and deposit them; reports and site sets go over LCM",
      swarm);
  removeWorldChoice(*swarmCmd);  // the climbing robots need the 3-D world
  swarmCmd->add_option("--lcm-url", swarm.lcmUrl,
                       "Also publish every robot's states and routes on this LCM bus, live (as "
                       "for `planner`; \"\": none)");

  swarmbuild::FluidicOptions fluidic;
  CLI::App* fluidicCmd = addRunCommand(
      app, "fluidic",
      "A planar assembly by physics: the planner's sites open as sinks in the simulated tank "
      "(Box2D), each captured module is a placement, then the planner re-plans",
      fluidic);
  removeWorldChoice(*fluidicCmd);  // the tank has one layer: the planar world, always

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
  swarmbuild::WorldConfig checkWorld;
  swarmbuild::addFlags(*checkCmd, checkWorld);

  swarmbuild::PlannerOptions planner;
  CLI::App* plannerCmd = app.add_subcommand(
      "planner",
      "The central planner as a service on an LCM bus: takes placement reports, publishes "
      "promotion sites, logs everything to OUT/events.lcm");
  addPlanningFlags(*plannerCmd, planner.planning);
  // A planner service plans in the 3-D world (its logs carry no world record).
  removeWorldChoice(*plannerCmd);
  swarmbuild::addFlags(*plannerCmd, planner);
  CLI::Option* resumeOpt = plannerCmd->get_option("--resume");
  for (const char* flag : {"--shape", "--assembled", "--samples", "--sites", "--heuristic",
                           "--site-safety", "--rates", "--seed", "--census", "--lease"}) {
    resumeOpt->excludes(plannerCmd->get_option(flag));
  }

  swarmbuild::ReportOptions report;
  CLI::App* reportCmd = addFlagsCommand(
      app, "report",
      "A reporter for tests and demos: answers each site set on the bus with one placement, "
      "drawn by the paper's arrival process (Gillespie) in simulated time",
      report);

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

  swarmbuild::TankOptions tank;
  CLI::App* tankCmd = addFlagsCommand(
      app, "tank",
      "The paper's Fig. 8 in a simulated tank (Box2D): the time a sink takes to attract an "
      "agitated module, per outlet configuration; writes the rates for --rates",
      tank);

  bool shapesJson = false;
  CLI::App* shapesCmd = app.add_subcommand("shapes", "List the built-in shapes");
  shapesCmd->add_flag("--json", shapesJson, "Print the list as JSON");

  swarmbuild::RenderOptions render;
  CLI::App* renderCmd = addLogCommand(
      app, "render",
      "A picture of one moment of a run, from its event log: cubes coloured by placement time, "
      "the missing cells as ghosts, the promoted sites, robots; rendered offscreen with MRPT",
      render);
  renderCmd->add_option_function<double>(
      "--at", [&render](double t) { render.at = t; },
      "Simulated time of the picture, seconds (default: the end of the run)");
  renderCmd->add_option("--out", render.out, "The PNG to write (default: RUN/render.png)");
  renderCmd->add_option("--scene", render.scene,
                        "Also write MRPT's .3Dscene of the moment (opens in SceneViewer3D)");
  swarmbuild::addFlags(*renderCmd, render.view);

  swarmbuild::AnimateOptions animate;
  CLI::App* animateCmd = addLogCommand(
      app, "animate",
      "A video of a run from its event log: frames of `render`, evenly spaced in simulated time, "
      "encoded by ffmpeg",
      animate);
  animateCmd->add_option("--out", animate.out, "The video to write: FILE.mp4 or FILE.gif")
      ->required();
  swarmbuild::addFlags(*animateCmd, animate.config);
  swarmbuild::addFlags(*animateCmd, animate.view);
  animateCmd->add_flag("--quiet,-q", animate.quiet, "No progress bar");

  swarmbuild::ExportOptions exportOptions;
  CLI::App* exportCmd = addLogCommand(
      app, "export",
      "A run's event log as tables for pandas: one per channel (a row per message, a column per "
      "field) and the time series (cubes built, sites outstanding, robots by mode)",
      exportOptions);
  exportCmd->add_option("--format", exportOptions.format, "csv or jsonl")->capture_default_str();
  exportCmd->add_option("--out", exportOptions.out,
                        "The directory to write (default: export/ in the run's directory)");
  swarmbuild::addRunDirectoryFlags(*exportCmd);

  std::string flagsCommand;
  bool flagsJson = false;
  CLI::App* flagsCmd = app.add_subcommand(
      "flags", "List the flags a command takes, with type, default and allowed range");
  flagsCmd->add_option("command", flagsCommand, "The command, e.g. swarm")->required();
  flagsCmd->add_flag("--json", flagsJson, "Print the list as JSON");

  // An unknown first word is a misspelt command, not a missing one.
  std::vector<std::string> names;
  if (argc > 1 && argv[1][0] != '-') {
    for (const CLI::App* sub : app.get_subcommands([](const CLI::App*) { return true; })) {
      names.push_back(sub->get_name());
    }
    if (std::find(names.begin(), names.end(), argv[1]) != names.end()) names.clear();
  }
  if (!names.empty()) {
    return userError(fmt::format("unknown command {}: expected one of {} (see --help)", argv[1],
                                 fmt::join(names, ", ")));
  }
  try {
    app.parse(argc, argv);
    // --preset paper sets what no explicit flag set (apps/paper_preset.hpp).
    for (auto [cmd, o] : {std::pair{assembleCmd, &assemble.planning}, std::pair{planCmd, &plan},
                          std::pair{asyncCmd, &async.planning}}) {
      if (*cmd) swarmbuild::applyPreset(*cmd, o->preset.preset, o->world.world, o->planner);
    }
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    return userError(std::string(e.what()) + " (see --help)");
  } catch (const swarmbuild::Error& e) {
    return userError(e.what());
  }

  try {
    if (*assembleCmd) return swarmbuild::runAssemble(assemble);
    if (*planCmd) return swarmbuild::runPlan(plan);
    if (*asyncCmd) return swarmbuild::runAsync(async);
    if (*swarmCmd) return swarmbuild::runSwarmCommand(swarm);
    if (*fluidicCmd) return swarmbuild::runFluidicCommand(fluidic);
    if (*checkCmd) return swarmbuild::runCheck(checkShape, checkJson, checkSeed, checkWorld.world);
    if (*shapesCmd) return swarmbuild::runShapes(shapesJson);
    if (*plannerCmd) return swarmbuild::runPlanner(planner);
    if (*reportCmd) return swarmbuild::runReport(report);
    if (*replayCmd) return swarmbuild::runReplay(replay);
    if (*renderCmd) return swarmbuild::runRender(render);
    if (*animateCmd) return swarmbuild::runAnimate(animate);
    if (*exportCmd) return swarmbuild::runExport(exportOptions);
    if (*tankCmd) return swarmbuild::runTank(tank);
    if (*flagsCmd) return swarmbuild::runFlags(app, flagsCommand, flagsJson);
  } catch (const swarmbuild::ValidatedOnly& v) {
    fmt::print("swarmbuild {}: valid (--validate-only: nothing was run)\n", v.command);
    return 0;
  } catch (const swarmbuild::Error& e) {
    return userError(e.what());
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmbuild: internal error: %s\n", e.what());
    return 70;
  }
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    swarmbuild::recordCommandLine(argc, argv);
    const int code = runProgram(argc, argv);
    swarmbuild::closeRunManifest(code);
    return code;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmbuild: internal error: %s\n", e.what());
  } catch (...) {
    std::fputs("swarmbuild: internal error\n", stderr);
  }
  return 70;
}
