// A run's directory as the program keeps it: the manifest, the refusal of another run's outputs
// and --force, --validate-only, `swarmbuild flags COMMAND --json`, and --threads 0 taking the
// CPUs the process may use. Real processes, real files.
#include "tests/support/program_test.hpp"

#include <gtest/gtest.h>
#include <sched.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using nlohmann::json;
using swarmbuild::support::slurp;
using Result = swarmbuild::support::ProgramResult;

class RunDirectoryTest : public swarmbuild::support::ProgramTest {
 protected:
  RunDirectoryTest() : ProgramTest("run-directory") {}
  json manifest(const fs::path& out) { return json::parse(slurp(out / "manifest.json")); }
};

TEST_F(RunDirectoryTest, TheManifestSaysHowTheRunWasMade) {
  const fs::path out = dir_ / "a";
  const Result r = run("assemble --shape wall --seed 3 --quiet --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  const json m = manifest(out);
  EXPECT_EQ(m["command"], "assemble");
  EXPECT_EQ(m["command_line"], std::string(SWARMBUILD_BINARY) +
                                   " assemble --shape wall --seed 3 --quiet --out " + out.string());
  EXPECT_EQ(m["argv"].size(), 9u);
  EXPECT_EQ(m["swarmbuild"], SWARMBUILD_VERSION_TEXT);
  EXPECT_TRUE(m["git_commit"].is_string());
  EXPECT_FALSE(m["git_commit"].get<std::string>().empty());
  char host[256] = {};
  gethostname(host, sizeof(host) - 1);
  EXPECT_EQ(m["host"], std::string(host));
  // ISO 8601 UTC, the end not before the start (the same format orders as text).
  const std::string start = m["start"], end = m["end"];
  EXPECT_EQ(start.size(), 24u) << start;
  EXPECT_EQ(start.back(), 'Z');
  EXPECT_LE(start, end);
  EXPECT_EQ(m["exit_code"], 0);
  EXPECT_EQ(m["outputs"], json::array({"events.lcm", "manifest.json", "placements.csv",
                                       "stages.csv", "summary.json"}));
  // A word with a space or a quote is quoted so that a shell reads it back whole.
  const fs::path odd = dir_ / "it's here";
  const Result q = run("assemble --shape wall --quiet --out \"" + odd.string() + "\"");
  ASSERT_EQ(q.code, 0) << q.err;
  const std::string line = manifest(odd)["command_line"];
  EXPECT_NE(line.find("--out '" + (dir_ / "it").string() + "'\\''s here'"), std::string::npos)
      << line;
}

TEST_F(RunDirectoryTest, AnotherRunsOutputsAreRefusedUnlessForced) {
  const fs::path out = dir_ / "shared";
  ASSERT_EQ(run("assemble --shape wall --quiet --out " + out.string()).code, 0);
  ASSERT_TRUE(fs::exists(out / "stages.csv"));
  fs::create_directories(out / "notes");
  { std::ofstream(out / "README.txt") << "mine\n"; }
  const Result refused = run("swarm --shape wall --robots 3 --quiet --out " + out.string());
  EXPECT_EQ(refused.code, 2);
  EXPECT_EQ(refused.err, "swarmbuild: error: --out " + out.string() +
                             ": holds another run's outputs (events.lcm, manifest.json, "
                             "placements.csv, stages.csv, summary.json): pass --force to clear "
                             "them, or choose another directory\n");
  EXPECT_TRUE(fs::exists(out / "stages.csv"));  // nothing was touched
  const Result forced = run("swarm --shape wall --robots 3 --quiet --force --out " + out.string());
  ASSERT_EQ(forced.code, 0) << forced.err;
  // No stale stages.csv beside the swarm run; files that are not a run's are kept.
  EXPECT_FALSE(fs::exists(out / "stages.csv"));
  EXPECT_TRUE(fs::exists(out / "robots.csv"));
  EXPECT_EQ(slurp(out / "README.txt"), "mine\n");
  EXPECT_TRUE(fs::is_directory(out / "notes"));
  EXPECT_EQ(manifest(out)["command"], "swarm");
  EXPECT_EQ(manifest(out)["outputs"], json::array({"events.lcm", "manifest.json", "placements.csv",
                                                   "robots.csv", "summary.json", "target.xyz"}));
  // The same command again is another run too.
  EXPECT_EQ(run("swarm --shape wall --robots 3 --quiet --out " + out.string()).code, 2);
}

TEST_F(RunDirectoryTest, ValidateOnlyChecksEverythingAndWritesNothing) {
  const fs::path out = dir_ / "never";
  for (const char* command : {"assemble", "async", "swarm"}) {
    const Result ok =
        run(std::string(command) + " --shape wall --validate-only --out " + out.string());
    EXPECT_EQ(ok.code, 0) << command << ": " << ok.err;
    EXPECT_EQ(ok.out, "swarmbuild " + std::string(command) +
                          ": valid (--validate-only: nothing was run)\n");
  }
  const Result badValue = run("swarm --robots 0 --validate-only --out " + out.string());
  EXPECT_EQ(badValue.code, 2);
  EXPECT_EQ(badValue.err, "swarmbuild: error: --robots 0: expected 1 to 100000\n");
  const Result badMap = run("async --shape no-such-shape --validate-only --out " + out.string());
  EXPECT_EQ(badMap.code, 2);
  EXPECT_NE(badMap.err.find("no-such-shape"), std::string::npos) << badMap.err;
  const Result badRates = run("assemble --rates 1,2 --validate-only --out " + out.string());
  EXPECT_EQ(badRates.code, 2);
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(RunDirectoryTest, FlagsListsACommandsFlagsFromItsFieldLists) {
  const Result r = run("flags swarm --json");
  ASSERT_EQ(r.code, 0) << r.err;
  const json j = json::parse(r.out);
  EXPECT_EQ(j["command"], "swarm");
  json robots, shape, seed, shortcut, out;
  for (const json& f : j["flags"]) {
    if (f["name"] == "robots") robots = f;
    if (f["name"] == "shape") shape = f;
    if (f["name"] == "seed") seed = f;
    if (f["name"] == "shortcut") shortcut = f;
    if (f["name"] == "out") out = f;
  }
  EXPECT_EQ(robots["flag"], "--robots");
  EXPECT_EQ(robots["short"], "-R");
  EXPECT_EQ(robots["type"], "int");
  EXPECT_EQ(robots["default"], "10");
  EXPECT_EQ(robots["min"], 1.0);
  EXPECT_EQ(robots["max"], 100000.0);
  EXPECT_EQ(robots["expected"], "1 to 100000");
  EXPECT_EQ(robots["from_field_list"], true);
  EXPECT_EQ(shape["type"], "text");
  EXPECT_EQ(shape["default"], "hand");
  EXPECT_EQ(seed["type"], "uint");
  EXPECT_EQ(shortcut["type"], "switch");
  EXPECT_EQ(out["type"], "text");
  EXPECT_EQ(out["from_field_list"], false);
  const Result assemble = run("flags assemble --json");
  ASSERT_EQ(assemble.code, 0);
  bool retargetRepeatable = false;
  const json assembleFlags = json::parse(assemble.out);
  for (const json& f : assembleFlags["flags"]) {
    if (f["name"] == "retarget") retargetRepeatable = f["repeatable"];
  }
  EXPECT_TRUE(retargetRepeatable);
  const Result unknown = run("flags swarn --json");
  EXPECT_EQ(unknown.code, 2);
  EXPECT_EQ(unknown.err.rfind("swarmbuild: error: flags swarn: unknown command: expected one "
                              "of assemble, async, swarm",
                              0),
            0u)
      << unknown.err;
}

TEST_F(RunDirectoryTest, ThreadsZeroTakesTheCpusTheProcessMayUse) {
  const fs::path out = dir_ / "t";
  // Slurm's count wins over a larger affinity mask.
  setenv("SLURM_CPUS_PER_TASK", "1", 1);
  const Result slurm = run("assemble --shape wall --quiet --threads 0 --out " + out.string());
  unsetenv("SLURM_CPUS_PER_TASK");
  ASSERT_EQ(slurm.code, 0) << slurm.err;
  EXPECT_EQ(manifest(out)["threads"], json({{"requested", 0}, {"used", 1}, {"allowed_cpus", 1}}));

  // An affinity of one CPU, inherited by the child, is one thread.
  cpu_set_t saved, one;
  ASSERT_EQ(sched_getaffinity(0, sizeof(saved), &saved), 0);
  CPU_ZERO(&one);
  for (int c = 0; c < CPU_SETSIZE; ++c) {
    if (CPU_ISSET(c, &saved)) {
      CPU_SET(c, &one);
      break;
    }
  }
  ASSERT_EQ(sched_setaffinity(0, sizeof(one), &one), 0);
  const Result pinned =
      run("assemble --shape wall --quiet --force --threads 0 --out " + out.string());
  ASSERT_EQ(sched_setaffinity(0, sizeof(saved), &saved), 0);
  ASSERT_EQ(pinned.code, 0) << pinned.err;
  EXPECT_EQ(manifest(out)["threads"]["used"], 1);

  // Unrestricted: every CPU of the mask; an explicit count is kept as given.
  ASSERT_EQ(run("assemble --shape wall --quiet --force --threads 0 --out " + out.string()).code, 0);
  EXPECT_EQ(manifest(out)["threads"]["used"], CPU_COUNT(&saved));
  ASSERT_EQ(run("assemble --shape wall --quiet --force --threads 3 --out " + out.string()).code, 0);
  EXPECT_EQ(manifest(out)["threads"]["used"], 3);
}

}  // namespace
