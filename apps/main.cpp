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
    if (*checkCmd) return swarmbuild::runCheck(checkShape, checkJson, checkSeed);
    if (*shapesCmd) return swarmbuild::runShapes(shapesJson);
  } catch (const swarmbuild::Error& e) {
    std::fprintf(stderr, "swarmbuild: error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "swarmbuild: internal error: %s\n", e.what());
    return 70;
  }
  return 2;
}
