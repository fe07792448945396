// The swarmbuild program as a user meets it: real processes, real files, exit codes and the
// exact error texts.
#include "tests/support/program_test.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace {

namespace fs = std::filesystem;

using swarmbuild::support::slurp;
using Result = swarmbuild::support::ProgramResult;

using CliTest = swarmbuild::support::ProgramTest;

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
  // The process's own usage, measured: some CPU time and at least a MiB of memory.
  EXPECT_GT(summary["cpu_seconds"].get<double>(), 0.0);
  EXPECT_GT(summary["peak_rss_mib"].get<double>(), 1.0);
  EXPECT_EQ(summary["samples"], 40);
  EXPECT_EQ(summary["heuristic"], "quickest");
  const Result rc = run("assemble --shape wall --seed 5 --out " + (dir_ / "c").string());
  ASSERT_EQ(rc.code, 0);
  EXPECT_NE(placements, slurp(dir_ / "c" / "placements.csv"));
  // Every run's LCM traffic, byte-identical for the same seed.
  const std::string log = slurp(fs::path(a) / "events.lcm");
  EXPECT_GT(log.size(), 5000u);
  EXPECT_EQ(log.substr(0, 4), std::string("\xED\xA1\xDA\x01"));  // the LCM sync word
  EXPECT_EQ(log, slurp(fs::path(b) / "events.lcm"));
  EXPECT_NE(log, slurp(dir_ / "c" / "events.lcm"));
  EXPECT_NE(ra.out.find("events.lcm"), std::string::npos);
}

TEST_F(CliTest, ReplayCheckReproducesAnAssembleRun) {
  const std::string a = (dir_ / "a").string(), r = (dir_ / "r").string();
  const Result live = run("assemble --shape arch --seed 3 --rates-at 50:case2 --out " + a);
  ASSERT_EQ(live.code, 0) << live.err;
  const Result replay = run("replay " + a + "/events.lcm --check --out " + r);
  ASSERT_EQ(replay.code, 0) << replay.err;
  EXPECT_NE(replay.out.find("check: 276 site sets and 2 statuses reproduced exactly"),
            std::string::npos)
      << replay.out;
  EXPECT_NE(replay.out.find("276 received, 276 applied; 0 duplicate"), std::string::npos)
      << replay.out;
  // The same summary line as the live run (less its wall time), and the same files.
  const auto line = [](const std::string& out, const std::string& start) {
    const std::size_t at = out.find(start);
    return at == std::string::npos ? "" : out.substr(at, out.find('\n', at) - at);
  };
  const std::string liveLine = line(live.out, "complete: ");
  EXPECT_EQ(liveLine.substr(0, liveLine.rfind(", ")), line(replay.out, "complete: "));
  EXPECT_EQ(slurp(fs::path(a) / "placements.csv"), slurp(fs::path(r) / "placements.csv"));
  EXPECT_EQ(slurp(fs::path(a) / "stages.csv"), slurp(fs::path(r) / "stages.csv"));
  auto liveSummary = nlohmann::json::parse(slurp(fs::path(a) / "summary.json"));
  auto replaySummary = nlohmann::json::parse(slurp(fs::path(r) / "summary.json"));
  for (const char* key : {"command", "wall_seconds", "cpu_seconds", "peak_rss_mib", "outputs"}) {
    liveSummary.erase(key);
    replaySummary.erase(key);
  }
  // The preset is how the command line was written; the log holds the values it gave.
  liveSummary.erase("preset");
  for (const char* key : {"node", "lease", "epochs", "reports", "conflicts", "held", "off_target",
                          "log", "events", "until", "check"}) {
    EXPECT_TRUE(replaySummary.contains(key)) << key;
    replaySummary.erase(key);
  }
  EXPECT_EQ(liveSummary, replaySummary);
  const std::string built = slurp(fs::path(r) / "assembled.xyz");
  EXPECT_EQ(std::count(built.begin(), built.end(), '\n'), 277);  // a comment, then each cube
}

TEST_F(CliTest, ReplayUntilStopsAtASimulatedTime) {
  const std::string a = (dir_ / "a").string(), r = (dir_ / "r").string();
  ASSERT_EQ(run("assemble --shape wall --seed 2 --out " + a).code, 0);
  const Result replay = run("replay " + a + "/events.lcm --until 10 --check --out " + r);
  ASSERT_EQ(replay.code, 0) << replay.err;
  // The cubes placed by t = 10 s, by the live run's own record.
  int expected = 0;
  std::istringstream csv(slurp(fs::path(a) / "placements.csv"));
  std::string row;
  std::getline(csv, row);
  while (std::getline(csv, row)) {
    const std::size_t c1 = row.find(','), c2 = row.find(',', c1 + 1);
    expected += std::stod(row.substr(c1 + 1, c2 - c1 - 1)) <= 10 ? 1 : 0;
  }
  EXPECT_GT(expected, 0);
  EXPECT_LT(expected, 32);
  EXPECT_NE(
      replay.out.find("until 10.000000 s simulated: " + std::to_string(expected) + " cubes known"),
      std::string::npos)
      << replay.out;
  EXPECT_NE(replay.out.find("INCOMPLETE: " + std::to_string(expected) + " of 32"),
            std::string::npos);
  const std::string built = slurp(fs::path(r) / "assembled.xyz");
  EXPECT_EQ(std::count(built.begin(), built.end(), '\n'), expected + 1);
  // The state at 10 s is a valid start for a new run.
  EXPECT_EQ(run("assemble --shape wall --assembled " + r + "/assembled.xyz --quiet --out " +
                (dir_ / "b").string())
                .code,
            0);
}

TEST_F(CliTest, APlannerNodeRunsStopsAndResumes) {
  // memq:// keeps it in one process: nobody reports, so it plans epoch 0 and goes idle.
  const std::string p = (dir_ / "p").string(), q = (dir_ / "q").string();
  const fs::path built = write("built.xyz", "0 0 0\n1 0 0\n9 9 0\n");
  const Result first = run("planner --shape wall --census " + built.string() +
                           " --lease 30 --lcm-url memq:// --max-idle 0.2 --out " + p);
  ASSERT_EQ(first.code, 0) << first.err;
  EXPECT_NE(first.out.find("no message for 0.2 s (--max-idle)"), std::string::npos) << first.out;
  EXPECT_NE(first.out.find("2 cubes from censuses"), std::string::npos) << first.out;
  const auto summary = nlohmann::json::parse(slurp(fs::path(p) / "summary.json"));
  EXPECT_EQ(summary["reports"]["census_cubes"], 2);
  EXPECT_EQ(summary["reports"]["not_in_target"], 1);
  EXPECT_EQ(summary["off_target"], nlohmann::json::parse("[[9,9,0]]"));
  EXPECT_EQ(summary["epochs"], 1);
  EXPECT_EQ(summary["lease"], 30.0);
  EXPECT_NE(first.out.find("seed 1, lease 30 s"), std::string::npos) << first.out;
  // Resumed from its own log, in the same directory: it goes on where it stopped, with the
  // lease its start status carries.
  const Result second =
      run("planner --resume " + p + "/events.lcm --lcm-url memq:// --max-idle 0.2 --out " + p);
  ASSERT_EQ(second.code, 0) << second.err;
  EXPECT_NE(second.out.find("resumed from " + p + "/events.lcm at epoch 1"), std::string::npos)
      << second.out;
  EXPECT_NE(second.out.find("lease 30 s"), std::string::npos) << second.out;
  EXPECT_EQ(nlohmann::json::parse(slurp(fs::path(p) / "summary.json"))["lease"], 30.0);
  EXPECT_NE(second.out.find("2 cubes from censuses"), std::string::npos) << second.out;
  const Result check = run("replay --check " + p + "/events.lcm");
  EXPECT_EQ(check.code, 0) << check.err;
  EXPECT_NE(check.out.find("1 site sets and 4 statuses reproduced exactly"), std::string::npos)
      << check.out;
  // An assemble log can be resumed too: the planner starts where that run ended.
  ASSERT_EQ(run("assemble --shape wall --quiet --out " + q).code, 0);
  const Result after =
      run("planner --resume " + q + "/events.lcm --lcm-url memq:// --until-complete --out " +
          (dir_ / "r").string());
  EXPECT_EQ(after.code, 0) << after.err;
  EXPECT_NE(after.out.find("complete: 32 of 32 cubes"), std::string::npos) << after.out;
}

TEST_F(CliTest, BadLogsAndBusFlagsGiveOneClearErrorAndExitCode2) {
  const fs::path text = write("notalog.lcm", "hello world\n");
  const std::string a = (dir_ / "a").string();
  ASSERT_EQ(run("assemble --shape wall --quiet --out " + a).code, 0);
  const std::string log = slurp(fs::path(a) / "events.lcm");
  const fs::path cut = write("cut.lcm", log.substr(0, log.size() - 7));
  const struct {
    std::string args;
    std::string message;
  } cases[] = {
      {"replay " + (dir_ / "missing.lcm").string(), "missing.lcm: no such event log"},
      {"replay " + text.string(),
       "notalog.lcm: byte 0: event 0: expected the LCM sync word 0xEDA1DA01"},
      {"replay " + cut.string(), "cut.lcm: byte"},
      {"replay " + a + "/events.lcm --until -3", "--until -3: expected a simulated time"},
      {"replay", "log is required"},
      {"planner --lcm-url nosuch://", "--lcm-url \"nosuch://\": not a transport swarmbuild uses"},
      {"planner --max-idle -1 --lcm-url memq://", "--max-idle -1: expected a number of seconds"},
      {"planner --republish 0 --lcm-url memq://", "--republish 0: expected a number of seconds"},
      {"planner --resume " + a + "/events.lcm --shape hand", "excludes"},
      {"planner --resume " + a + "/events.lcm --lease 30", "--resume excludes --lease"},
      {"planner --lease -1 --lcm-url memq://",
       "--lease -1: expected a number of seconds, 0 (the sequential protocol) or from 1e-06"},
      {"planner --lease inf --lcm-url memq://", "--lease inf: expected a number of seconds"},
      {"planner --lease nan --lcm-url memq://", "--lease nan: expected a number of seconds"},
      {"planner --lease 1e-9 --lcm-url memq://", "--lease 1e-09: expected a number of seconds"},
      {"planner --resume " + text.string() + " --lcm-url memq://", "notalog.lcm: byte 0"},
      {"planner --census nosuchmap --lcm-url memq://", "nosuchmap: no such file"},
      {"report --rates 1,2 --lcm-url memq://", "--rates \"1,2\""},
      {"report --queue 0 --lcm-url memq://", "--queue 0: expected at least 1 message"},
      {"report --lag -1 --lcm-url memq://", "--lag -1: expected 0 to 1000000 site sets"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const bool planner = c.args.rfind("planner", 0) == 0;
    expectBadInput(c.args + (planner ? " --out " + (dir_ / "never").string() : ""), c.message);
    EXPECT_FALSE(fs::exists(dir_ / "never" / "summary.json"));
  }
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
      {"assemble --site-safety safe", "--site-safety safe: expected none or joint"},
      {"swarm --robots 0", "--robots 0: expected 1 to 100000"},
      {"swarm --seed -1", "--seed -1: expected a whole number from 0 to 18446744073709551615"},
      {"assemble --seed 1.5", "--seed 1.5: expected a whole number"},
      {"swarm --controller greedy", "--controller greedy: expected waiting, nearest or oldest"},
      {"swarm --pickup-time -1", "--pickup-time -1: expected seconds >= 0"},
      {"swarm --motion-iterations 0", "--motion-iterations 0: expected at least 1"},
      {"swarm --headroom 0", "--headroom 0: expected 1 to 1024 cells"},
      {"asemble --shape hand", "unknown command asemble: expected one of assemble, async"},
      {"swarm --failure-mode explode", "--failure-mode explode: expected stall or vanish"},
      {"swarm --message-loss 1", "--message-loss 1: expected a probability in [0, 1)"},
      {"swarm --cache-radius 1", "--cache-radius 1: expected 2 or more cells"},
      {"async --robots -5", "--robots -5: expected 1 to 100000"},
      {"async --lease 0", "--lease 0: expected a positive number of seconds"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.args);
    const bool assemble = c.args.rfind("plan", 0) != 0;  // the commands that write outputs
    expectBadInput(c.args + (assemble ? " --out " + (dir_ / "never").string() : ""), c.message);
    EXPECT_FALSE(fs::exists(dir_ / "never" / "summary.json"));
  }
}

TEST_F(CliTest, SwarmWritesItsOutputsAndTheyCheckOut) {
  const fs::path out = dir_ / "swarm";
  const Result r =
      run("swarm --shape wall --robots 8 --message-loss 0.2 --seed 3 --out " + out.string());
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("complete: 32 of 32 cubes"), std::string::npos) << r.out;
  const std::string placements = slurp(out / "placements.csv");
  EXPECT_EQ(placements.rfind("step,t,x,y,z,robot,site_epoch\n", 0), 0u);
  EXPECT_EQ(std::count(placements.begin(), placements.end(), '\n'), 33);
  const std::string robots = slurp(out / "robots.csv");
  EXPECT_EQ(std::count(robots.begin(), robots.end(), '\n'), 9);
  const auto summary = nlohmann::json::parse(slurp(out / "summary.json"));
  for (const char* key : {"complete", "total_time", "wall_seconds", "robots", "dead_states",
                          "invalid_placements", "messages_sent", "messages_lost", "plan_time_ms",
                          "motion_plan_time_ms", "swarm", "site_safety", "seed"}) {
    EXPECT_TRUE(summary.contains(key)) << key;
  }
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["dead_states"], 0);
  EXPECT_GT(summary["messages_lost"].get<int64_t>(), 0);
  EXPECT_GT(summary["cpu_seconds"].get<double>(), 0.0);
  EXPECT_GT(summary["peak_rss_mib"].get<double>(), 1.0);
  EXPECT_TRUE(fs::exists(out / "target.xyz"));
  // The log replays with every site set reproduced.
  const Result replay = run("replay --check " + (out / "events.lcm").string());
  EXPECT_EQ(replay.code, 0) << replay.err;
  EXPECT_NE(replay.out.find("reproduced exactly"), std::string::npos) << replay.out;
}

TEST_F(CliTest, AsyncReportsADeadStateOnlyWithoutSafety) {
  const Result safe =
      run("async --shape wall --robots 30 --message-delay 3 --out " + (dir_ / "a").string());
  EXPECT_EQ(safe.code, 0) << safe.err;
  const Result paper =
      run("async --shape wall --robots 30 --message-delay 3 --site-safety none "
          "--out " +
          (dir_ / "b").string());
  EXPECT_EQ(paper.code, 3) << paper.out;
  EXPECT_NE(paper.err.find("dead state after"), std::string::npos) << paper.err;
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
    expectBadInput("check --shape " + write(c.name, c.text).string(), c.message);
  }
}

}  // namespace
