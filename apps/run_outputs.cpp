#include "apps/run_outputs.hpp"

#include "apps/config_flags.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>
#include <sys/resource.h>

#include <algorithm>
#include <cstdlib>
#include <fstream>
#include <numeric>

namespace swarmbuild {

std::string formatTime(SimTime t) {
  return fmt::format("{}{}.{:06}", t < 0 ? "-" : "", std::abs(t) / kMicrosPerSecond,
                     std::abs(t) % kMicrosPerSecond);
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

Json distributionJson(std::vector<double> v) {
  if (v.empty()) return nullptr;
  std::sort(v.begin(), v.end());
  const double sum = std::accumulate(v.begin(), v.end(), 0.0);
  return {{"count", v.size()},
          {"mean", sum / static_cast<double>(v.size())},
          {"median", v[v.size() / 2]},
          {"p95", v[std::min(v.size() - 1, v.size() * 95 / 100)]},
          {"max", v.back()}};
}

void addPlannerParameters(Json& summary, const PlannerConfig& planner, const AttachmentRates& rates,
                          uint64_t seed) {
  // The planner's field list less `threads`: the results do not depend on it, and a replay
  // (which may sample on other threads) must describe the same run.
  const Json fields = fieldsJson(planner);
  for (const auto& [key, value] : fields.items()) {
    if (key != "threads") summary[key] = value;
  }
  summary["rates"] = ratesJson(rates);
  summary["seed"] = seed;
}

Json countersJson(const ReportCounters& c) {
  Json json = Json::object();
  ReportCounters::forEachCounter(
      c, [&](std::string_view name, int64_t value, std::string_view) { json[name] = value; });
  return json;
}

std::string placementsCsv(const AssemblyRun& run) {
  std::string s = "step,t,x,y,z,k,stage\n";
  for (const PlacementRecord& p : run.placements) {
    s += fmt::format("{},{},{},{},{},{},{}\n", p.step, formatTime(p.t), p.cell.x, p.cell.y,
                     p.cell.z, p.configuration, p.stage);
  }
  return s;
}

std::string depositsCsv(const std::vector<DepositRecord>& deposits) {
  std::string s = "step,t,x,y,z,robot,site_epoch\n";
  for (const DepositRecord& p : deposits) {
    s += fmt::format("{},{},{},{},{},{},{}\n", p.step, formatTime(p.t), p.cell.x, p.cell.y,
                     p.cell.z, p.robot, p.siteEpoch);
  }
  return s;
}

std::string stagesCsv(const AssemblyRun& run) {
  std::string s =
      "stage,t,remaining,samples,failed_samples,sites_found,sites_chosen,estimate,normal_low,"
      "normal_high,gamma_low,gamma_high,calibrated_estimate,calibrated_low,calibrated_high\n";
  for (const StageRecord& r : run.stages) {
    const TimeEstimate& e = r.estimate;
    s += fmt::format("{},{},{},{},{},{},{},", r.stage, formatTime(r.t), r.remaining, r.samples,
                     r.failedSamples, r.sitesFound, r.sitesChosen);
    s += e.valid ? fmt::format("{:.9g},{:.9g},{:.9g},{:.9g},{:.9g},", e.expected, e.normalLow,
                               e.normalHigh, e.gammaLow, e.gammaHigh)
                 : ",,,,,";
    const CalibratedEstimate& c = r.calibrated;
    s += c.valid ? fmt::format("{:.9g},{:.9g},{:.9g}\n", c.expected, c.low, c.high) : ",,\n";
  }
  return s;
}

Json summaryJson(const RunDescription& d, const AssemblyRun& run) {
  const std::size_t placed = run.placements.size();
  const double total = toSeconds(run.totalTime);
  const EstimateCoverage coverage = measureCoverage(run);
  int failedSamples = 0;
  for (const StageRecord& s : run.stages) failedSamples += s.failedSamples;

  Json summary;
  summary["swarmbuild"] = SWARMBUILD_VERSION;
  summary["command"] = d.command;
  summary["shape"] = d.shape;
  summary["world"] = toString(d.world);
  summary["cubes"] = run.finalTargetCubes;
  summary["initially_assembled"] = d.initiallyBuilt;
  summary["placed"] = placed;
  summary["complete"] = run.complete;
  summary["dead_state"] = run.stuck;
  summary["total_time"] = total;
  summary["time_per_cube"] = placed > 0 ? total / static_cast<double>(placed) : 0.0;
  summary["samples"] = d.planner.samples;
  summary["sites"] = d.planner.sites;
  summary["heuristic"] = toString(d.planner.heuristic);
  summary["site_safety"] = toString(d.planner.siteSafety);
  summary["rates"] = ratesJson(d.rates);
  summary["seed"] = d.seed;
  summary["assembled_map"] = d.assembledMap.empty() ? Json(nullptr) : Json(d.assembledMap);
  summary["stages"] = run.stages.size();
  summary["samples_drawn"] = static_cast<int64_t>(run.stages.size()) * d.planner.samples;
  summary["failed_samples"] = failedSamples;
  double sitesChosen = 0;
  for (const StageRecord& s : run.stages) sitesChosen += s.sitesChosen;
  summary["mean_sites_per_stage"] =
      run.stages.empty() ? 0.0 : sitesChosen / static_cast<double>(run.stages.size());
  summary["configuration_counts"] = {{"k1", run.configurationCounts[0]},
                                     {"k2", run.configurationCounts[1]},
                                     {"k3", run.configurationCounts[2]}};
  summary["first_estimate"] =
      run.stages.empty() ? Json(nullptr) : estimateJson(run.stages.front().estimate);
  summary["estimate_coverage"] = {
      {"stages", coverage.stages},
      {"normal", coverage.normal},
      {"gamma", coverage.gamma},
      {"mean_relative_error", coverage.meanRelativeError},
      {"calibrated_stages", coverage.calibratedStages},
      {"calibrated", coverage.calibrated},
      {"calibrated_mean_relative_error", coverage.calibratedMeanRelativeError}};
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
  summary["wall_seconds"] = d.wallSeconds ? Json(*d.wallSeconds) : Json(nullptr);
  if (d.wallSeconds) {
    addProcessUsage(summary);
  } else {
    summary["cpu_seconds"] = nullptr;  // rebuilt from a log: not this run's process
    summary["peak_rss_mib"] = nullptr;
  }
  summary["outputs"] = d.outputs;
  return summary;
}

void addProcessUsage(Json& summary) {
  summary["cpu_seconds"] = nullptr;  // each stays null where it cannot be measured
  summary["peak_rss_mib"] = nullptr;
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    const auto seconds = [](const timeval& t) {
      return static_cast<double>(t.tv_sec) + 1e-6 * static_cast<double>(t.tv_usec);
    };
    summary["cpu_seconds"] = seconds(usage.ru_utime) + seconds(usage.ru_stime);
  }
  // The high-water mark of this program's own memory. getrusage's ru_maxrss would not do: Linux
  // carries it over exec, so a program started by a large process (a Python study script)
  // reports that process's size.
  std::ifstream status("/proc/self/status");
  for (std::string line; std::getline(status, line);) {
    if (line.rfind("VmHWM:", 0) == 0) {
      summary["peak_rss_mib"] = std::stod(line.substr(6)) / 1024.0;  // kB
      break;
    }
  }
}

void createOutputDirectory(const std::string& dir) {
  const std::filesystem::path out(dir);
  std::error_code ec;
  std::filesystem::create_directories(out, ec);
  if (ec || !std::filesystem::is_directory(out)) {
    throw Error(fmt::format("--out {}: cannot create the directory ({})", dir,
                            ec ? ec.message() : "not a directory"));
  }
}

void writeFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
  out.close();
  if (!out) throw Error(fmt::format("{}: cannot write the file", path.string()));
}

void printRunSummary(const RunDescription& d, const AssemblyRun& run) {
  const std::size_t placed = run.placements.size();
  const double total = toSeconds(run.totalTime);
  const std::string wall = d.wallSeconds ? fmt::format(", {:.2f} s wall", *d.wallSeconds) : "";
  fmt::print("{}: {} of {} cubes placed in {:.1f} s simulated ({:.3f} s per cube), {} stages{}\n",
             run.complete ? "complete" : "INCOMPLETE", d.initiallyBuilt + placed,
             run.finalTargetCubes, total, placed > 0 ? total / static_cast<double>(placed) : 0.0,
             run.stages.size(), wall);
  if (!run.stages.empty() && run.stages.front().estimate.valid) {
    const EstimateCoverage coverage = measureCoverage(run);
    const TimeEstimate& e = run.stages.front().estimate;
    fmt::print(
        "first-stage estimate: {:.1f} s (95% sampling {:.1f}-{:.1f}, arrivals {:.1f}-{:.1f}); "
        "truth inside the arrival interval at {:.0f}% of stages\n",
        e.expected, e.normalLow, e.normalHigh, e.gammaLow, e.gammaHigh, 100 * coverage.gamma);
  }
}

}  // namespace swarmbuild
