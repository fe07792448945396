#pragma once

#include "planner/assembly_run.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/lattice_world.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/async_assembly.hpp"
#include "world/bus/messages.hpp"

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace swarmbuild {

using Json = nlohmann::ordered_json;

/// What a run was, for its summary: the same fields whether it ran live (`assemble`,
/// `planner`) or was rebuilt from its log (`replay`).
struct RunDescription {
  std::string command;  ///< "assemble", "planner", "replay".
  std::string shape;    ///< The first target's source.
  std::size_t initiallyBuilt = 0;
  std::size_t censusCubes = 0;  ///< Cubes a planner learnt from a census, not a placement.
  PlannerConfig planner;
  AttachmentRates rates;  ///< The rates at the start.
  uint64_t seed = 1;
  std::string assembledMap;                ///< Where the cubes built at the start came from, or "".
  std::optional<double> wallSeconds;       ///< Wall-clock duration (the apps' only clock use).
  std::vector<std::string> outputs;        ///< File names written next to summary.json.
  LatticeWorld world = LatticeWorld::k3d;  ///< The world of the rules.
};

/// Exact decimal seconds of a simulated time ("12.000250").
std::string formatTime(SimTime t);

Json ratesJson(const AttachmentRates& r);
Json estimateJson(const TimeEstimate& e);
/// count, mean, median, p95 and max of `values` (null when empty): timings in summaries.
Json distributionJson(std::vector<double> values);
/// What this process has used so far, as summaries report it beside `wall_seconds` (measurements
/// only, like the wall clock; never an input to a run): `cpu_seconds` (user and system) and
/// `peak_rss_mib` (the maximum resident set size, MiB: VmHWM of /proc/self/status; null where
/// there is none), from getrusage and /proc.
void addProcessUsage(Json& summary);
/// Adds the planner's parameters (samples, sites, heuristic, site safety, rates, seed).
void addPlannerParameters(Json& summary, const PlannerConfig& planner, const AttachmentRates& rates,
                          uint64_t seed);

/// Every counter of a planner node (ReportCounters' field list), by name.
Json countersJson(const ReportCounters& counters);

/// placements.csv and stages.csv (README: output files).
std::string placementsCsv(const AssemblyRun& run);
std::string stagesCsv(const AssemblyRun& run);
/// placements.csv of `async` and `swarm`: step,t,x,y,z,robot,site_epoch.
std::string depositsCsv(const std::vector<DepositRecord>& deposits);

/// summary.json's object.
Json summaryJson(const RunDescription& description, const AssemblyRun& run);

/// Creates `dir` (and parents) for --out. Throws Error naming the flag value.
void createOutputDirectory(const std::string& dir);
/// Writes a whole file. Throws Error naming the path.
void writeFile(const std::filesystem::path& path, const std::string& text);

/// The lines every run prints: "{complete|INCOMPLETE}: ... cubes placed in ... s simulated
/// (...), N stages[, W s wall]" and, with a first estimate, its interval and coverage.
void printRunSummary(const RunDescription& description, const AssemblyRun& run);

}  // namespace swarmbuild
