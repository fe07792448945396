// `swarmbuild fluidic` as a user meets it: its files, the log that `replay --check` reproduces,
// the same bytes for a seed, its flags for experiment files, one clear line for bad input.
#include "tests/support/program_test.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;
using swarmbuild::support::slurp;
using Result = swarmbuild::support::ProgramResult;

using FluidicCliTest = swarmbuild::support::ProgramTest;

// frame_post: a closed frame whose post must come before the frame shuts it in.
TEST_F(FluidicCliTest, BuildsAPlanarShapeReplaysExactlyAndRepeatsForASeed) {
  const fs::path a = dir_ / "a", b = dir_ / "b";
  const Result ra = run("fluidic --shape frame_post --seed 2 -q --out " + a.string());
  ASSERT_EQ(ra.code, 0) << ra.err;
  ASSERT_EQ(run("fluidic --shape frame_post --seed 2 -q --out " + b.string()).code, 0);
  for (const char* f : {"placements.csv", "stages.csv", "events.lcm"}) {
    EXPECT_EQ(slurp(a / f), slurp(b / f)) << f;
  }
  EXPECT_TRUE(fs::exists(a / "manifest.json"));
  const std::string placements = slurp(a / "placements.csv");
  EXPECT_EQ(placements.rfind("step,t,x,y,z,k,module,site_epoch,open_for,sinks_open\n", 0), 0u);

  const auto s = nlohmann::json::parse(slurp(a / "summary.json"));
  EXPECT_EQ(s["command"], "fluidic");
  EXPECT_EQ(s["world"], "planar");
  EXPECT_EQ(s["complete"], true);
  EXPECT_EQ(s["placed"], 35);
  EXPECT_EQ(std::count(placements.begin(), placements.end(), '\n'), 1 + 35);
  EXPECT_EQ(s["illegal_captures"], 0);
  EXPECT_EQ(s["captures_off_site"], 0);
  EXPECT_EQ(s["fluidic"]["modules"], 20);
  EXPECT_GT(s["physics_steps"].get<int64_t>(), 0);
  for (const char* key : {"total_time", "time_per_cube", "wall_seconds", "speedup"}) {
    EXPECT_TRUE(s.contains(key)) << key;
  }
  int events = 0;
  for (const char* k : {"k1", "k2", "k3"}) {
    const auto& a3 = s["in_situ_attraction"][k];
    events += a3["events"].get<int>();
    for (const char* key : {"exposure", "mean", "standard_error"}) {
      EXPECT_TRUE(a3.contains(key)) << k << " " << key;
    }
  }
  EXPECT_EQ(events, 35);

  const Result replay = run("replay --check " + (a / "events.lcm").string());
  ASSERT_EQ(replay.code, 0) << replay.out << replay.err;
  EXPECT_NE(replay.out.find("reproduced exactly"), std::string::npos) << replay.out;
  EXPECT_NE(replay.out.find("complete: 35 of 35"), std::string::npos) << replay.out;

  // Another run's directory is refused, as for every run command.
  const Result again = run("fluidic --shape frame_post -q --out " + a.string());
  EXPECT_EQ(again.code, 2);
  EXPECT_NE(again.err.find("--out"), std::string::npos) << again.err;
}

TEST_F(FluidicCliTest, ItsFlagsAreListedForExperimentFiles) {
  const Result r = run("flags fluidic --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  bool modules = false, world = false;
  for (const auto& f : j["flags"]) {
    if (f["name"] == "modules") {
      modules = true;
      EXPECT_EQ(f["default"], "20");
    }
    world = world || f["name"] == "world";
  }
  EXPECT_TRUE(modules);
  EXPECT_FALSE(world) << "the tank is planar: --world is not a flag of fluidic";
}

TEST_F(FluidicCliTest, BadInputsGiveOneClearLine) {
  expectBadInput("fluidic --modules 0", "--modules 0: expected 1 to 200 modules");
  expectBadInput("fluidic --shape wall", "is above z = 0: the planar world");
  expectBadInput("fluidic --shape comb --max-time 0", "--max-time 0");
  expectBadInput("fluidic --shape comb --world planar", "--world");
  const std::string missing = (dir_ / "none.json").string();
  expectBadInput("fluidic --shape comb --rates " + missing,
                 "--rates " + missing + ": cannot open the rates file");
  const std::string notJson = write("bad.json", "{\"E1\": 3,").string();
  expectBadInput("fluidic --shape comb --rates " + notJson, "not a rates file");
  expectBadInput("fluidic --shape comb --modules 190 --margin 1 --out " + (dir_ / "r").string(),
                 "--modules 190: no room for that many modules");
  EXPECT_FALSE(fs::exists(dir_ / "r")) << "a refused run wrote its directory";
}

}  // namespace
