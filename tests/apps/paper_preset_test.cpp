// `--preset paper` as a user meets it: the paper's choices (each site safe on its own, no free
// path asked of hollow shapes) show in summary.json and plan's JSON with the preset's name, an
// explicit flag wins over the preset, a bad preset is one error line, and a 3d-open run replays.
#include "tests/support/program_test.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <string>

namespace {

namespace fs = std::filesystem;

using swarmbuild::support::slurp;
using Result = swarmbuild::support::ProgramResult;
using Json = nlohmann::json;

class PaperPresetTest : public swarmbuild::support::ProgramTest {
 protected:
  PaperPresetTest() : ProgramTest("paper_preset") {}

  // summary.json of `assemble ARGS` on the wall into its own directory.
  Json assemble(const std::string& name, const std::string& args) {
    const fs::path out = dir_ / name;
    const Result r = run("assemble --shape wall --quiet --out " + out.string() + " " + args);
    EXPECT_EQ(r.code, 0) << r.err;
    return Json::parse(slurp(out / "summary.json"));
  }
};

TEST_F(PaperPresetTest, DefaultsAreOursAndSaySo) {
  const Json dut = assemble("defaults", "");
  EXPECT_EQ(dut["preset"], "none");
  EXPECT_EQ(dut["site_safety"], "joint");
  EXPECT_EQ(dut["world"], "3d");
}

TEST_F(PaperPresetTest, PaperSetsSiteSafetyAndTheOpenWorld) {
  const Json dut = assemble("paper", "--preset paper");
  EXPECT_EQ(dut["preset"], "paper");
  EXPECT_EQ(dut["site_safety"], "none");
  EXPECT_EQ(dut["world"], "3d-open");
}

TEST_F(PaperPresetTest, AnExplicitFlagWinsOverThePreset) {
  const Json dut = assemble("explicit", "--preset paper --site-safety joint --world 3d");
  EXPECT_EQ(dut["preset"], "paper");
  EXPECT_EQ(dut["site_safety"], "joint");
  EXPECT_EQ(dut["world"], "3d");
  // The order of the flags does not matter.
  const Json other = assemble("explicit-first", "--site-safety joint --preset paper");
  EXPECT_EQ(other["site_safety"], "joint");
  EXPECT_EQ(other["world"], "3d-open");
}

TEST_F(PaperPresetTest, PlanAndAsyncTakeThePreset) {
  const Result plan = run("plan --shape wall --preset paper");
  ASSERT_EQ(plan.code, 0) << plan.err;
  const Json p = Json::parse(plan.out);
  EXPECT_EQ(p["preset"], "paper");
  EXPECT_EQ(p["site_safety"], "none");
  EXPECT_EQ(p["world"], "3d-open");
  const fs::path out = dir_ / "async";
  const Result async =
      run("async --shape wall --robots 3 --preset paper --quiet --out " + out.string());
  ASSERT_EQ(async.code, 0) << async.err;
  const Json a = Json::parse(slurp(out / "summary.json"));
  EXPECT_EQ(a["preset"], "paper");
  EXPECT_EQ(a["site_safety"], "none");
  EXPECT_EQ(a["world"], "3d-open");
}

TEST_F(PaperPresetTest, ABadPresetIsOneErrorLine) {
  expectBadInput("assemble --shape wall --preset papper --quiet --out " + (dir_ / "bad").string(),
                 "--preset \"papper\": unknown preset; expected none or paper");
  EXPECT_FALSE(fs::exists(dir_ / "bad" / "summary.json"));
}

TEST_F(PaperPresetTest, TheOpenWorldAssemblesAClosedShapeAndReplays) {
  // The vault: a closed box with a post inside. The open world asks no free path, and its log
  // says which world it planned in, so that the replay plans in the same one.
  const fs::path out = dir_ / "vault";
  const Result r = run("assemble --shape vault --preset paper --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const Json s = Json::parse(slurp(out / "summary.json"));
  EXPECT_TRUE(s["complete"].get<bool>());
  const Result replay = run("replay --check " + (out / "events.lcm").string());
  EXPECT_EQ(replay.code, 0) << replay.err << replay.out;
  // The 3-D world sees the vault's inside as enclosed; the open world sees nothing sealed.
  const Result closed = run("check --shape vault --json");
  ASSERT_EQ(closed.code, 0) << closed.err;
  EXPECT_GT(Json::parse(closed.out)["enclosed_empty_cells"].get<int>(), 0);
  const Result open = run("check --shape vault --world 3d-open --json");
  ASSERT_EQ(open.code, 0) << open.err;
  EXPECT_EQ(Json::parse(open.out)["enclosed_empty_cells"].get<int>(), 0);
}

}  // namespace
