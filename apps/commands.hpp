#pragma once

#include "agents/swarm.hpp"
#include "apps/paper_preset.hpp"
#include "apps/progress_bar.hpp"
#include "apps/run_outputs.hpp"
#include "planner/assembly_state.hpp"
#include "planner/calibrated_estimate.hpp"
#include "planner/lattice_world.hpp"
#include "planner/sampling_planner.hpp"
#include "world/async_assembly.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/planner_node.hpp"

#include <chrono>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// Flags shared by the planning subcommands.
struct PlanningOptions {
  PresetConfig preset;         ///< --preset: applied after parsing (applyPreset).
  std::string shape = "hand";  ///< MAP: a file or a built-in name.
  std::string assembled;       ///< Optional MAP of cubes already built.
  WorldConfig world;           ///< The world of the rules (--world).
  PlannerConfig planner;
  std::string rates = "experimental";
  uint64_t seed = 1;

  /// The field list (planner/config_fields.hpp): the planning flags of every command.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    PresetConfig::visitFields(self.preset, v);
    v.text("shape", self.shape,
           "Target shape map: a file (.xyz .txt .csv .layers .vox .binvox) or a built-in name "
           "(see `swarmbuild shapes`)");
    v.text("assembled", self.assembled,
           "Shape map of the cubes already built (a subset of the target)");
    WorldConfig::visitFields(self.world, v);
    PlannerConfig::visitFields(self.planner, v);
    v.text("rates", self.rates,
           "Expected attachment times by configuration k=1,2,3: experimental, case1, case2, "
           "case3 or E1,E2,E3 in seconds");
    v.field("seed", self.seed, "Master seed of the run", checks::kSeed);
  }
};

/// `swarmbuild assemble`: an on-line assembly under the paper's arrival model.
struct AssembleOptions {
  PlanningOptions planning;
  std::string out = "out/assemble";
  std::vector<std::string> retargets;    ///< "STEP:MAP"
  std::vector<std::string> rateChanges;  ///< "STEP:RATES"
  CalibratedEstimateConfig calibrated;   ///< docs/estimator.md
  bool quiet = false;
};

/// `swarmbuild async`: many depositors and lossy, delayed links (DESIGN.md section 3).
struct AsyncOptions {
  PlanningOptions planning;
  AsyncConfig config;
  std::string out = "out/async";
  bool quiet = false;
};

/// `swarmbuild swarm`: climbing robots with OMPL routes and structure caches (DESIGN.md 4).
struct SwarmOptions {
  PlanningOptions planning;
  SwarmConfig config;
  std::string lcmUrl;  ///< A live bus for the robots' states and routes; "": none.
  std::string out = "out/swarm";
  bool quiet = false;
};

/// `swarmbuild planner`: the central planner as a service on a message bus.
struct PlannerOptions {
  PlanningOptions planning;
  std::string census;  ///< MAP of the cubes present at the start (lenient: physical truth).
  std::string resume;  ///< LOG of an earlier planner to resume exactly where it stopped.
  PlannerNodeConfig node;
  std::string lcmUrl;  ///< "" is LCM's default (LCM_DEFAULT_URL, else udpm).
  std::string out = "out/planner";
  bool untilComplete = false;  ///< Exit when the target is complete (or dead).
  double maxIdle = 0;          ///< Exit after this many wall seconds without a message; 0: never.
  double republish = 1;        ///< Send the latest site set again after this many idle seconds.
  int queue = 100000;          ///< Messages each subscription holds.
  bool quiet = false;

  /// The field list of the service (the planning flags are PlanningOptions').
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.text("census", self.census,
           "Shape map of the cubes present at the start, as found (cubes outside the target or "
           "not yet connected are recorded, not refused)");
    v.text("resume", self.resume,
           "Event log of an earlier planner: resume exactly where it stopped (its target, "
           "configuration, state, counters, lease and epoch)");
    PlannerNodeConfig::visitFields(self.node, v);
    v.text("lcm-url", self.lcmUrl,
           "LCM URL: memq://, or udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304 between "
           "processes (\"\": LCM's default)");
    v.text("out", self.out, "Output directory (events.lcm, summary.json, ...)");
    v.field("until-complete", self.untilComplete,
            "Exit when the target is complete (or the state is dead)");
    v.field("max-idle", self.maxIdle,
            "Exit after this many wall-clock seconds without a message (0: never)",
            checks::kIdleSeconds);
    v.field("republish", self.republish,
            "Publish the latest site set again after this many idle wall-clock seconds",
            FieldCheck{0, checks::kInf, true, true, {}, "a number of seconds > 0"});
    v.field("queue", self.queue, "Messages held per subscription",
            checks::atLeast(1, "at least 1 message"));
    v.field("quiet", self.quiet, "Print nothing but errors");
  }
};

/// `swarmbuild report`: the paper's arrival process as a reporter on a bus.
struct ReportOptions {
  std::string lcmUrl;
  std::string name = "reporter";
  std::string rates = "experimental";  ///< The environment's true rates.
  uint64_t seed = 1;
  double maxIdle = 0;
  int queue = 100000;
  /// Site sets its cache lags behind the newest (ReporterService); 0: answers the newest.
  int lag = 0;
  bool quiet = false;

  /// The field list.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.text("lcm-url", self.lcmUrl, "LCM URL (as for `planner`)");
    v.text("name", self.name, "Reporter name, unique on the bus");
    v.text("rates", self.rates,
           "The environment's true expected attachment times (as for `assemble`)");
    v.field("seed", self.seed, "Seed of the arrivals (as for `assemble`)", checks::kSeed);
    v.field("max-idle", self.maxIdle,
            "Exit after this many wall-clock seconds without a message (0: never)",
            checks::kIdleSeconds);
    v.field("queue", self.queue, "Messages held per subscription",
            checks::atLeast(1, "at least 1 message"));
    v.field("lag", self.lag,
            "Site sets its cache lags behind: on each newer set it acts on the one this many sets "
            "older (a robot reading a lagging cache); 0: the newest",
            checks::between(0, 1000000, "0 to 1000000 site sets"));
    v.field("quiet", self.quiet, "Print nothing but errors");
  }
};

/// `swarmbuild replay`: a run rebuilt from its event log.
struct ReplayCommandOptions {
  std::string log;
  bool check = false;
  std::optional<double> until;  ///< Simulated seconds; nullopt: the whole log.
  std::string out;              ///< "" writes no files.
  int threads = 0;
};

/// The target and built cubes of --shape and --assembled. Throws Error for bad maps.
AssemblyState loadState(const PlanningOptions& o);

/// What a run of `async` or `swarm` starts from: the planning flags checked, the rates, the
/// state, and its output directory, created; in it the run's event log (events.lcm), open,
/// then a progress bar on stderr, and the wall clock, started.
struct RunStart {
  AttachmentRates rates;
  AssemblyState state;
  std::size_t initiallyBuilt = 0;
  std::filesystem::path out;
  EventLogWriter log;
  ProgressBar bar;  ///< Counts the cubes the run places, of those not initially built.
  std::chrono::steady_clock::time_point wallStart;

  /// For the run's progress callback: `assembled` counts the initially built cubes too.
  void progress(std::size_t assembled) { bar.update(assembled - initiallyBuilt); }
  /// After the run: clears the progress bar and flushes the log. Returns the wall seconds
  /// since the start (read before either). Throws Error if the flush fails.
  double finish();
};
/// The progress bar reads "`command` SHAPE" and is drawn unless `quiet`. Throws Error for bad
/// flags or maps, or an output directory or event log that cannot be made.
RunStart startRun(const PlanningOptions& o, const std::string& outDir, std::string_view command,
                  bool quiet);
/// The keys of such a run's summary.json that every transport model has: version, command,
/// shape, cubes, initially assembled, placed, complete, stop reason, times, dead states,
/// messages, plans and the planner node's counters.
Json transportRunSummary(std::string_view command, const RunStart& start, const TransportRun& run,
                         double wallSeconds);

/// Each returns the process exit code; bad input throws Error (exit code 2 in main).
int runAssemble(const AssembleOptions& options);
int runPlan(const PlanningOptions& options);
int runAsync(const AsyncOptions& options);
int runSwarmCommand(const SwarmOptions& options);
int runCheck(const std::string& shape, bool json, uint64_t seed,
             LatticeWorld world = LatticeWorld::k3d);
int runShapes(bool json);
int runPlanner(const PlannerOptions& options);
int runReport(const ReportOptions& options);
int runReplay(const ReplayCommandOptions& options);

}  // namespace swarmbuild
