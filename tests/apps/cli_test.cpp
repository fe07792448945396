// The swarmbuild program as a user meets it: real processes, real files, exit codes and the
// exact error texts.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

struct Result {
  int code = -1;
  std::string out;
  std::string err;
};

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

class CliTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("swarmbuild_cli_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  Result run(const std::string& args) {
    const fs::path out = dir_ / "stdout.txt", err = dir_ / "stderr.txt";
    const std::string command = std::string(SWARMBUILD_BINARY) + " " + args + " >" + out.string() +
                                " 2>" + err.string() + " </dev/null";
    const int status = std::system(command.c_str());
    Result r;
    r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    r.out = slurp(out);
    r.err = slurp(err);
    return r;
  }

  fs::path write(const std::string& name, const std::string& text) {
    const fs::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  fs::path dir_;
};

TEST_F(CliTest, AssembleWritesItsOutputsAndRepeatsForASeed) {
  const std::string a = (dir_ / "a").string(), b = (dir_ / "b").string();
  const Result ra = run("assemble --shape wall --seed 4 --out " + a);
  ASSERT_EQ(ra.code, 0) << ra.err;
  const Result rb = run("assemble --shape wall --seed 4 --out " + b);
  ASSERT_EQ(rb.code, 0) << rb.err;
  EXPECT_NE(ra.out.find("complete: 32 of 32 cubes"), std::string::npos) << ra.out;
  const std::string placements = slurp(fs::path(a) / "placements.csv");
  EXPECT_EQ(placements.rfind("step,t,x,y,z,k,stage\n", 0), 0u);
  EXPECT_EQ(std::count(placements.begin(), placements.end(), '\n'), 33);
  EXPECT_EQ(placements, slurp(fs::path(b) / "placements.csv"));
  EXPECT_EQ(slurp(fs::path(a) / "stages.csv"), slurp(fs::path(b) / "stages.csv"));
  const auto summary = nlohmann::json::parse(slurp(fs::path(a) / "summary.json"));
  for (const char* key : {"cubes", "complete", "total_time", "time_per_cube", "samples",
                          "wall_seconds", "seed", "sites", "heuristic", "rates", "shape"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["cubes"], 32);
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["seed"], 4);
  EXPECT_EQ(summary["samples"], 40);
  EXPECT_EQ(summary["heuristic"], "quickest");
  const Result rc = run("assemble --shape wall --seed 5 --out " + (dir_ / "c").string());
  ASSERT_EQ(rc.code, 0);
  EXPECT_NE(placements, slurp(dir_ / "c" / "placements.csv"));
}

TEST_F(CliTest, AssembleAcceptsOnlineChanges) {
  const fs::path small = write("small.xyz", "0 0 0\n1 0 0\n");
  const Result r = run("assemble --shape " + small.string() +
                       " --retarget 1:wall --rates-at "
                       "5:case1 --out " +
                       (dir_ / "o").string());
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = nlohmann::json::parse(slurp(dir_ / "o" / "summary.json"));
  EXPECT_EQ(summary["cubes"], 32);
  EXPECT_EQ(summary["final_target"], "wall");
  ASSERT_EQ(summary["changes"].size(), 2u);
  EXPECT_EQ(summary["changes"][0]["accepted"], true);
}

TEST_F(CliTest, PlanPrintsCandidatesSitesAndEstimate) {
  std::string slab;
  for (int x = 0; x < 3; ++x)
    for (int y = 0; y < 3; ++y) slab += std::to_string(x) + " " + std::to_string(y) + " 0\n";
  const fs::path target = write("slab.xyz", slab);
  const fs::path built = write("built.xyz", "0 0 0\n");
  const Result r =
      run("plan --shape " + target.string() + " --assembled " + built.string() + " --sites 2");
  ASSERT_EQ(r.code, 0) << r.err;
  const auto plan = nlohmann::json::parse(r.out);
  EXPECT_EQ(plan["status"], "ok");
  EXPECT_EQ(plan["remaining"], 8);
  EXPECT_EQ(plan["sites"].size(), 2u);
  ASSERT_GE(plan["candidates"].size(), 2u);
  for (const char* key : {"x", "y", "z", "count", "mean_cost"}) {
    EXPECT_TRUE(plan["candidates"][0].contains(key)) << key;
  }
  EXPECT_TRUE(plan["estimate"].contains("expected"));
}

TEST_F(CliTest, CheckAndShapes) {
  const Result check = run("check --shape shell");
  EXPECT_EQ(check.code, 0) << check.err;
  EXPECT_NE(check.out.find("admissible: yes"), std::string::npos) << check.out;
  const Result shapes = run("shapes");
  EXPECT_EQ(shapes.code, 0);
  EXPECT_NE(shapes.out.find("hand"), std::string::npos);
  EXPECT_NE(shapes.out.find("619 cubes"), std::string::npos) << shapes.out;
  EXPECT_EQ(run("assemble --help").code, 0);
}

TEST_F(CliTest, BadFlagsGiveOneClearErrorAndExitCode2) {
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"assemble --sites 0", "--sites 0: expected at least 1 site"},
      {"assemble --samples -3", "--samples -3: expected at least 1 sample"},
      {"assemble --heuristic fastest", "--heuristic \"fastest\": unknown heuristic"},
      {"assemble --rates 1,2", "--rates \"1,2\""},
      {"assemble --retarget wall", "--retarget \"wall\": expected STEP:VALUE"},
      {"assemble --bogus", "bogus"},
      {"plan --shape nosuchshape", "nosuchshape: no such file, and not a built-in shape"},
      {"plan --sites 0", "--sites 0: expected at least 1 site"},
      {"assemble --samples many", "--samples"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const bool assemble = c.args.rfind("assemble", 0) == 0;
    const Result r = run(c.args + (assemble ? " --out " + (dir_ / "never").string() : ""));
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << "one line: " << r.err;
    EXPECT_FALSE(fs::exists(dir_ / "never" / "summary.json"));
  }
}

TEST_F(CliTest, BadMapsGiveOneClearErrorAndExitCode2) {
  const struct {
    std::string name, text, message;
  } cases[] = {
      {"empty.xyz", "# nothing\n", "has no cubes"},
      {"token.xyz", "0 0 0\n1 a 0\n", "token.xyz:2:"},
      {"short.xyz", "0 0 0\n1 0\n", "short.xyz:2: expected 3 integers"},
      {"below.xyz", "0 0 0\n0 0 -1\n", "below the ground"},
      {"floating.xyz", "0 0 0\n5 5 5\n5 5 6\n", "(5,5,5)"},
      {"far.xyz", "-1000000000 0 0\n1000000000 0 0\n", "spans"},
      {"fake.vox", "0 0 0\n", "fake.vox"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.name);
    const fs::path p = write(c.name, c.text);
    const Result r = run("check --shape " + p.string());
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find(c.message), std::string::npos) << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
  }
}

}  // namespace
