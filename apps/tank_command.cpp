// `swarmbuild tank`: the paper's Fig. 8 experiment in the simulated tank (world/tank), with its
// outputs: trials.csv, summary.json, rates.json and attraction_times.png.
#include "apps/tank_command.hpp"

#include "apps/config_flags.hpp"
#include "apps/progress_bar.hpp"
#include "apps/run_outputs.hpp"
#include "maps/error.hpp"
#include "world/view/renderer.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <span>
#include <string>
#include <vector>

namespace swarmbuild {

int TankOptions::parseConfiguration(std::string_view text) {
  if (text == "all") return 0;
  if (text == "1" || text == "2" || text == "3") return text[0] - '0';
  throw Error(fmt::format("--configuration {}: expected 1, 2, 3 or all", text));
}

std::string TankOptions::showConfiguration(const int& k) {
  return k == 0 ? "all" : std::to_string(k);
}

namespace {

// A JSON number, or null where it is not finite (no fit without an event).
Json number(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

Json fitJson(const tank::AttractionResult& r) {
  const tank::ExponentialFit& f = r.fit;
  Json j;
  j["configuration"] = r.configuration;
  j["trials"] = f.trials;
  j["events"] = f.events;
  j["censored"] = f.censored;
  j["exposure"] = f.exposure;
  j["mean"] = number(f.mean);
  j["standard_error"] = number(f.standardError);
  j["rate"] = number(f.events > 0 ? f.rate : NAN);
  j["rate_ci95"] = {number(f.events > 0 ? f.rateLow : NAN), number(f.rateHigh)};
  j["ks_statistic"] = f.ksStatistic;
  j["ks_p_value"] = f.ksPValue;
  return j;
}

}  // namespace

int runTank(const TankOptions& options) {
  options.config.validate();
  const tank::AttractionConfig& config = options.config;
  std::vector<int> configurations;
  if (options.configuration == 0) {
    configurations = {1, 2, 3};
  } else {
    configurations = {options.configuration};
  }
  createOutputDirectory(options.out);
  const std::filesystem::path out(options.out);

  ProgressBar bar("tank", configurations.size() * static_cast<std::size_t>(config.trials),
                  !options.quiet);
  std::size_t done = 0;
  tank::AttractionCost cost;
  const auto wallStart = std::chrono::steady_clock::now();
  std::vector<tank::AttractionResult> results;
  for (const int k : configurations) {
    tank::AttractionResult r;
    r.configuration = k;
    r.trials = tank::runAttractionTrials(config, k, options.seed, &cost,
                                         [&bar, &done] { bar.update(++done); });
    std::vector<double> times;
    // A plain array of flags: std::vector<bool> has no contiguous storage for a span.
    const auto censored = std::make_unique<bool[]>(r.trials.size());
    for (std::size_t i = 0; i < r.trials.size(); ++i) {
      times.push_back(r.trials[i].time);
      censored[i] = r.trials[i].censored;
    }
    r.fit = tank::fitExponential(times, std::span<const bool>(censored.get(), times.size()),
                                 config.cap);
    results.push_back(std::move(r));
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wallStart).count();
  bar.finish();

  std::string csv = "configuration,trial,time,censored\n";
  for (const tank::AttractionResult& r : results) {
    for (const tank::AttractionTrial& t : r.trials) {
      csv += fmt::format("{},{},{},{}\n", t.configuration, t.trial, formatTime(fromSeconds(t.time)),
                         t.censored ? 1 : 0);
    }
  }
  writeFile(out / "trials.csv", csv);

  Json summary;
  summary["version"] = SWARMBUILD_VERSION;
  summary["command"] = "tank";
  summary["configurations"] = Json::array();
  for (const tank::AttractionResult& r : results) summary["configurations"].push_back(fitJson(r));
  summary["simulated_seconds"] = cost.simulatedSeconds;
  summary["box2d_steps"] = cost.substeps;
  summary["wall_seconds"] = wall;
  summary["simulated_seconds_per_wall_second"] =
      wall > 0 ? Json(cost.simulatedSeconds / wall) : Json(nullptr);
  summary["parameters"] = fieldsJson(options);
  std::vector<std::string> outputs = {"trials.csv", "summary.json", "attraction_times.png"};

  bool allFitted = true;
  for (const tank::AttractionResult& r : results) allFitted = allFitted && r.fit.events > 0;
  if (results.size() == 3 && allFitted) {
    Json rates;
    for (const tank::AttractionResult& r : results) {
      rates[fmt::format("E{}", r.configuration)] = r.fit.mean;
    }
    for (const tank::AttractionResult& r : results) {
      rates[fmt::format("E{}_se", r.configuration)] = r.fit.standardError;
    }
    rates["source"] =
        fmt::format("swarmbuild tank --trials {} --seed {}", config.trials, options.seed);
    writeFile(out / "rates.json", rates.dump(2) + "\n");
    outputs.push_back("rates.json");
  }
  summary["outputs"] = outputs;
  writeFile(out / "summary.json", summary.dump(2) + "\n");
  renderer().writeAttractionFigure((out / "attraction_times.png").string(), results, config.cap);

  fmt::print("swarmbuild tank: {} trials per configuration, {} modules, seed {}\n", config.trials,
             config.tank.modules, options.seed);
  for (const tank::AttractionResult& r : results) {
    const tank::ExponentialFit& f = r.fit;
    if (f.events == 0) {
      fmt::print("k={}: no capture in {} trials (all censored at {:g} s)\n", r.configuration,
                 f.trials, config.cap);
      continue;
    }
    fmt::print(
        "k={}: mean {:.2f} s +- {:.2f} (SE), rate {:.3f}/s [{:.3f}, {:.3f}], KS p = {:.3f}, "
        "{} censored\n",
        r.configuration, f.mean, f.standardError, f.rate, f.rateLow, f.rateHigh, f.ksPValue,
        f.censored);
  }
  fmt::print("physics: {:.0f} simulated s in {:.2f} wall s ({:.0f} x real time)\n",
             cost.simulatedSeconds, wall, wall > 0 ? cost.simulatedSeconds / wall : 0.0);
  fmt::print("outputs: {}/{{{}}}\n", out.string(), fmt::join(outputs, ","));
  if (!allFitted) {
    std::fprintf(stderr,
                 "swarmbuild: a configuration had no capture before --cap %g s: no rate for it "
                 "(rates.json not written)\n",
                 config.cap);
    return 3;
  }
  return 0;
}

}  // namespace swarmbuild
