// `swarmbuild tank` as a user meets it: its files, their repeatability for a seed, the rates it
// writes read back by `assemble --rates FILE`, and one clear error line for each bad input.
#include "tests/support/program_test.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;
using swarmbuild::support::slurp;
using Result = swarmbuild::support::ProgramResult;

using TankCliTest = swarmbuild::support::ProgramTest;

TEST_F(TankCliTest, WritesItsFilesAndRepeatsForASeed) {
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string();
  const Result ra = run("tank --trials 4 --seed 3 -q --out " + a);
  ASSERT_EQ(ra.code, 0) << ra.err;
  const Result rb = run("tank --trials 4 --seed 3 -q --out " + b);
  ASSERT_EQ(rb.code, 0) << rb.err;
  const std::string trials = slurp(fs::path(a) / "trials.csv");
  EXPECT_EQ(trials, slurp(fs::path(b) / "trials.csv"));
  EXPECT_EQ(trials.rfind("configuration,trial,time,censored\n", 0), 0u);
  EXPECT_EQ(std::count(trials.begin(), trials.end(), '\n'), 1 + 3 * 4);
  EXPECT_EQ(slurp(fs::path(a) / "rates.json"), slurp(fs::path(b) / "rates.json"));
  const std::string png = slurp(fs::path(a) / "attraction_times.png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");

  const auto summary = nlohmann::json::parse(slurp(fs::path(a) / "summary.json"));
  ASSERT_EQ(summary["configurations"].size(), 3u);
  for (const auto& c : summary["configurations"]) {
    EXPECT_EQ(c["trials"], 4);
    for (const char* key :
         {"mean", "standard_error", "rate", "rate_ci95", "ks_p_value", "censored", "events"}) {
      EXPECT_TRUE(c.contains(key)) << key;
    }
    EXPECT_LE(c["rate_ci95"][0].get<double>(), c["rate"].get<double>());
    EXPECT_GE(c["rate_ci95"][1].get<double>(), c["rate"].get<double>());
  }
  EXPECT_EQ(summary["parameters"]["modules"], 4);
  EXPECT_EQ(summary["parameters"]["sink_strength"], 60.0);
  EXPECT_EQ(summary["parameters"]["configuration"], "all");

  // Another seed, other trials.
  const Result rc = run("tank --trials 4 --seed 4 -q --out " + (dir_ / "c").string());
  ASSERT_EQ(rc.code, 0) << rc.err;
  EXPECT_NE(trials, slurp(dir_ / "c" / "trials.csv"));
}

TEST_F(TankCliTest, OneConfigurationAloneGivesItsSameTrials) {
  ASSERT_EQ(run("tank --trials 3 -q --out " + (dir_ / "all").string()).code, 0);
  const Result r = run("tank --trials 3 --configuration 2 -q --out " + (dir_ / "two").string());
  ASSERT_EQ(r.code, 0) << r.err;
  std::istringstream all(slurp(dir_ / "all" / "trials.csv"));
  std::string line, twos = "configuration,trial,time,censored\n";
  while (std::getline(all, line)) {
    if (line.rfind("2,", 0) == 0) twos += line + "\n";
  }
  EXPECT_EQ(slurp(dir_ / "two" / "trials.csv"), twos);
  EXPECT_FALSE(fs::exists(dir_ / "two" / "rates.json"));  // it needs all three
}

TEST_F(TankCliTest, RatesJsonRoundTripsIntoAssemble) {
  ASSERT_EQ(run("tank --trials 3 -q --out " + (dir_ / "t").string()).code, 0);
  const fs::path ratesFile = dir_ / "t" / "rates.json";
  const auto rates = nlohmann::json::parse(slurp(ratesFile));
  const Result r = run("assemble --shape wall --rates " + ratesFile.string() + " -q --out " +
                       (dir_ / "a").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir_ / "a" / "summary.json"));
  for (const char* k : {"E1", "E2", "E3"}) {
    EXPECT_EQ(summary["rates"][k].get<double>(), rates[k].get<double>()) << k;
  }
  EXPECT_EQ(summary["rates"]["name"], ratesFile.string());
}

TEST_F(TankCliTest, BadInputsGiveOneClearLine) {
  expectBadInput("tank --modules 0", "--modules 0: expected 1 to 200 modules");
  expectBadInput("tank --trials 0", "--trials 0: expected 1 to 1000000 trials");
  expectBadInput("tank --configuration 4", "--configuration 4: expected 1, 2, 3 or all");
  expectBadInput("tank --warmup-min 5 --warmup-max 1",
                 "--warmup-max 1: expected at least --warmup-min (5)");
  expectBadInput("tank --modules 150 --margin 1 --trials 1",
                 "--modules 150: no room for that many modules");
  expectBadInput("tank --margin 100 --flow-resolution 16",
                 "--flow-resolution 16 in a 202 x 202 cm tank: 1.04458e+07 flow grid points");
  const std::string missing = (dir_ / "none.json").string();
  expectBadInput("assemble --shape wall --rates " + missing,
                 "--rates " + missing + ": cannot open the rates file");
  const std::string notJson = write("bad.json", "{\"E1\": 3,").string();
  expectBadInput("assemble --shape wall --rates " + notJson,
                 "--rates " + notJson + ": not a rates file: parse error at line 1");
  const std::string noE2 = write("noe2.json", R"({"E1": 3, "E3": 2})").string();
  expectBadInput("assemble --shape wall --rates " + noE2,
                 "--rates " + noE2 + ": key \"E2\" is missing; expected a positive");
  const std::string negative = write("neg.json", R"({"E1": 3, "E2": -1, "E3": 2})").string();
  expectBadInput("plan --shape wall --rates " + negative,
                 "--rates " + negative + ": key \"E2\" is -1; expected a positive");
  const std::string list = write("list.json", "[1, 2, 3]").string();
  expectBadInput("assemble --shape wall --rates " + list, "expected a JSON object");
}

}  // namespace
