// The planner node and a reporter as separate processes over udpm://, and lcm-logplayer
// replaying a log onto a bus where a planner node listens. All traffic stays inside a network
// namespace that the test creates (its own loopback, with the multicast route) and deletes;
// where namespaces are not permitted, the test is skipped.
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

extern char** environ;

namespace {

namespace fs = std::filesystem;

constexpr const char* kUrl = "udpm://239.255.76.67:7667?ttl=0&recv_buf_size=4194304";
// Upper bound on any one process (the test itself normally takes a few seconds).
constexpr const char* kProcessTimeout = "60";

using swarmbuild::support::slurp;

// Runs a shell command, its output to `output` (default: discarded); returns the exit code.
int shell(const std::string& command, const std::string& output = "/dev/null") {
  const int status = std::system((command + " >" + output + " 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

// A child process, its stdout and stderr in one file.
class Child {
 public:
  Child(const std::vector<std::string>& args, const fs::path& output) {
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    posix_spawn_file_actions_t actions;
    posix_spawn_file_actions_init(&actions);
    posix_spawn_file_actions_addopen(&actions, STDOUT_FILENO, output.c_str(),
                                     O_WRONLY | O_CREAT | O_TRUNC, 0644);
    posix_spawn_file_actions_adddup2(&actions, STDOUT_FILENO, STDERR_FILENO);
    posix_spawn_file_actions_addopen(&actions, STDIN_FILENO, "/dev/null", O_RDONLY, 0);
    if (posix_spawnp(&pid_, argv[0], &actions, nullptr, argv.data(), environ) != 0) pid_ = -1;
    posix_spawn_file_actions_destroy(&actions);
  }
  ~Child() { wait(); }
  bool started() const { return pid_ > 0; }
  /// The exit code, or -1 if it did not exit normally.
  int wait() {
    if (pid_ <= 0) return code_;
    int status = 0;
    if (waitpid(pid_, &status, 0) == pid_) code_ = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    pid_ = -1;
    return code_;
  }

 private:
  pid_t pid_ = -1;
  int code_ = -1;
};

// A network namespace of our own, with loopback up and the multicast route; deleted (its
// processes ended first, by their ids) when the test ends, pass or fail.
class NetworkNamespace {
 public:
  /// Without `multicastRoute`, udpm cannot start in it (as on a host without the route).
  explicit NetworkNamespace(bool multicastRoute = true) {
    static int counter = 0;
    name_ = "swarmbuild_test_" + std::to_string(getpid()) + "_" + std::to_string(++counter);
    created_ = shell("ip netns add " + name_) == 0;
    if (!created_) return;
    ready_ = shell(exec("ip link set lo up")) == 0 &&
             (!multicastRoute || shell(exec("ip route add 224.0.0.0/4 dev lo")) == 0);
  }
  ~NetworkNamespace() {
    if (!created_) return;
    // Anything still running in it (a failed test) is ended by its pid.
    std::istringstream pids(capture("ip netns pids " + name_));
    for (pid_t pid; pids >> pid;) kill(pid, SIGKILL);
    shell("ip netns del " + name_);
  }
  bool created() const { return created_; }
  bool ready() const { return ready_; }
  std::string exec(const std::string& command) const {
    return "ip netns exec " + name_ + " " + command;
  }
  /// argv for a program run inside the namespace, under `timeout`.
  std::vector<std::string> argv(std::vector<std::string> program) const {
    std::vector<std::string> a = {"ip", "netns", "exec", name_, "timeout", kProcessTimeout};
    a.insert(a.end(), program.begin(), program.end());
    return a;
  }

 private:
  static std::string capture(const std::string& command) {
    std::string out;
    if (FILE* p = popen(command.c_str(), "r")) {
      char buffer[256];
      while (fgets(buffer, sizeof buffer, p) != nullptr) out += buffer;
      pclose(p);
    }
    return out;
  }

  std::string name_;
  bool created_ = false;
  bool ready_ = false;
};

class PlannerProcessTest : public ::testing::Test {
 protected:
  void SetUp() override {
    namespace_ = std::make_unique<NetworkNamespace>();
    if (!namespace_->created()) {
      GTEST_SKIP() << "network namespaces are not permitted here (`ip netns add` failed: it "
                      "needs root or CAP_SYS_ADMIN); the multi-process udpm test needs one of "
                      "its own, so that no traffic leaves it";
    }
    ASSERT_TRUE(namespace_->ready()) << "could not set up loopback and the multicast route";
  }
  void TearDown() override { namespace_.reset(); }

  int runHere(const std::string& args, const std::string& output = "/dev/null") {
    return shell(std::string(SWARMBUILD_BINARY) + " " + args, output);
  }

  /// What a planner and its lagging reporters did (runLagging). (clang-tidy 14 takes the
  /// implicit, noexcept moves of nlohmann::json for throwing ones.)
  struct LaggingRun {  // NOLINT(bugprone-exception-escape)
    int planner = -1;  ///< The planner's exit code.
    std::string plannerOutput;
    nlohmann::json summary;
    fs::path log;                ///< The planner's events.lcm.
    std::vector<int> reporters;  ///< Their exit codes.
    std::vector<std::string> reporterOutputs;
    std::vector<int> staleReports;  ///< Each reporter's reports on a set older than the newest.
    std::string name;

    /// One line for the test's output: what the run did.
    std::string describe() const {
      std::ostringstream line;
      line << name << ": exit " << planner;
      if (summary.is_null()) return line.str() + ", no summary.json";
      line << ", " << (summary["dead_state"] == true ? "DEAD" : "not dead") << ", "
           << summary["placed"] << " placed, " << summary["epochs"] << " epochs, "
           << summary["reports"]["already_full"] << " already full, "
           << summary["reports"]["conflict"] << " conflicts, " << summary["reports"]["unsupported"]
           << " held; reports on stale site sets:";
      for (int n : staleReports) line << " " << n;
      return line.str();
    }
  };

  /// A planner on `shape` with `--lease lease` and `--seed seed`, and `lags.size()` reporters
  /// r1, r2, ... (seeds 1, 2, ...) whose caches lag lags[i] site sets behind (`report --lag`),
  /// all started before the planner and listening when it publishes its first site set.
  LaggingRun runLagging(const std::string& name, const std::string& shape, const std::string& lease,
                        int seed, const std::vector<int>& lags) {
    const fs::path out = dir_ / name;
    fs::create_directories(out);
    std::vector<std::string> names;
    std::vector<std::unique_ptr<Child>> reporters;
    for (std::size_t i = 0; i < lags.size(); ++i) {
      const std::string id = std::to_string(i + 1);  // its name and its seed
      names.push_back(std::string("r").append(id));
      reporters.push_back(std::make_unique<Child>(
          namespace_->argv({SWARMBUILD_BINARY, "report", "--lcm-url", kUrl, "--name", names[i],
                            "--seed", id, "--lag", std::to_string(lags[i]), "--max-idle", "20"}),
          out / (names[i] + ".txt")));
    }
    // A reporter prints its first line once it has subscribed.
    const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
    for (const std::string& reporter : names) {
      while (slurp(out / (reporter + ".txt")).find("answering site sets") == std::string::npos &&
             std::chrono::steady_clock::now() < deadline) {
        std::this_thread::sleep_for(std::chrono::milliseconds(10));
      }
    }
    LaggingRun run;
    run.name = name;
    {
      Child node(namespace_->argv({SWARMBUILD_BINARY, "planner", "--shape", shape, "--seed",
                                   std::to_string(seed), "--lease", lease, "--lcm-url", kUrl,
                                   "--until-complete", "--max-idle", "20", "--republish", "0.2",
                                   "--out", (out / "planner").string()}),
                 out / "planner.txt");
      run.planner = node.started() ? node.wait() : -1;
    }
    run.plannerOutput = slurp(out / "planner.txt");
    run.log = out / "planner" / "events.lcm";
    if (fs::exists(out / "planner" / "summary.json")) {
      run.summary = nlohmann::json::parse(slurp(out / "planner" / "summary.json"));
    }
    for (std::size_t i = 0; i < lags.size(); ++i) {
      run.reporters.push_back(reporters[i]->wait());
      run.reporterOutputs.push_back(slurp(out / (names[i] + ".txt")));
      // "... N placements reported (M on a site set older than the newest), ..."
      const std::string& text = run.reporterOutputs.back();
      const std::size_t at = text.find(" on a site set older than the newest");
      const std::size_t open = text.rfind('(', at);
      run.staleReports.push_back(at == std::string::npos || open == std::string::npos
                                     ? -1
                                     : std::stoi(text.substr(open + 1, at - open - 1)));
    }
    std::printf("[ INFO     ] %s\n", run.describe().c_str());
    return run;
  }

  swarmbuild::support::ScratchDir scratch_{"process"};
  fs::path dir_ = scratch_.path();
  std::unique_ptr<NetworkNamespace> namespace_;
};

TEST_F(PlannerProcessTest, PlannerAndReporterAsProcessesMakeTheSameRunAsAssemble) {
  const fs::path planner = dir_ / "planner";
  Child reporter(namespace_->argv({SWARMBUILD_BINARY, "report", "--lcm-url", kUrl, "--seed", "4",
                                   "--max-idle", "20"}),
                 dir_ / "reporter.txt");
  Child node(namespace_->argv({SWARMBUILD_BINARY, "planner", "--shape", "wall", "--seed", "4",
                               "--lcm-url", kUrl, "--until-complete", "--max-idle", "20",
                               "--republish", "0.2", "--out", planner.string()}),
             dir_ / "planner.txt");
  ASSERT_TRUE(reporter.started() && node.started());
  EXPECT_EQ(node.wait(), 0) << slurp(dir_ / "planner.txt");
  EXPECT_EQ(reporter.wait(), 0) << slurp(dir_ / "reporter.txt");
  EXPECT_NE(slurp(dir_ / "reporter.txt").find("32 placements reported"), std::string::npos)
      << slurp(dir_ / "reporter.txt");

  // The same seed in one process: the same placements, at the same simulated times, and the
  // same stages.
  ASSERT_EQ(runHere("assemble --shape wall --seed 4 --quiet --out " + (dir_ / "a").string()), 0);
  EXPECT_EQ(slurp(planner / "placements.csv"), slurp(dir_ / "a" / "placements.csv"));
  EXPECT_EQ(slurp(planner / "stages.csv"), slurp(dir_ / "a" / "stages.csv"));
  const auto summary = nlohmann::json::parse(slurp(planner / "summary.json"));
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["reports"]["applied"], 32);
  EXPECT_EQ(summary["reports"]["undecodable"], 0);

  // The planner's own log replays with every site set reproduced.
  const fs::path out = dir_ / "replay.txt";
  EXPECT_EQ(runHere("replay --check " + (planner / "events.lcm").string(), out.string()), 0);
  EXPECT_NE(slurp(out).find("reproduced exactly"), std::string::npos) << slurp(out);
}

TEST_F(PlannerProcessTest, WithoutAMulticastRouteUdpmIsOneClearError) {
  NetworkNamespace noRoute(/*multicastRoute=*/false);
  ASSERT_TRUE(noRoute.ready());
  Child node(noRoute.argv({SWARMBUILD_BINARY, "planner", "--shape", "wall", "--lcm-url", kUrl,
                           "--out", (dir_ / "never").string()}),
             dir_ / "planner.txt");
  EXPECT_EQ(node.wait(), 2);
  const std::string err = slurp(dir_ / "planner.txt");
  EXPECT_NE(err.find("swarmbuild: error: --lcm-url \"" + std::string(kUrl) +
                     "\": LCM could not start this transport"),
            std::string::npos)
      << err;
  EXPECT_NE(err.find("ip route add 224.0.0.0/4 dev lo"), std::string::npos);
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_FALSE(fs::exists(dir_ / "never"));
}

TEST_F(PlannerProcessTest, LcmLogplayerReplaysALogOntoABusWhereAPlannerListens) {
  if (shell("command -v lcm-logplayer") != 0) {
    GTEST_SKIP() << "lcm-logplayer is not installed (Debian: liblcm-bin)";
  }
  const fs::path a = dir_ / "a";
  ASSERT_EQ(runHere("assemble --shape wall --seed 6 --quiet --out " + a.string()), 0);
  const fs::path listener = dir_ / "listener";
  Child node(
      namespace_->argv({SWARMBUILD_BINARY, "planner", "--shape", "wall", "--seed", "6", "--lcm-url",
                        kUrl, "--until-complete", "--max-idle", "20", "--out", listener.string()}),
      dir_ / "planner.txt");
  ASSERT_TRUE(node.started());
  // The node subscribes before it writes its first event: once the log has bytes, it listens.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (!(fs::exists(listener / "events.lcm") && fs::file_size(listener / "events.lcm") > 0) &&
         std::chrono::steady_clock::now() < deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_TRUE(fs::exists(listener / "events.lcm")) << slurp(dir_ / "planner.txt");
  Child player(namespace_->argv({"lcm-logplayer", "--speed", "50", "--lcm-url", kUrl,
                                 (a / "events.lcm").string()}),
               dir_ / "player.txt");
  EXPECT_EQ(player.wait(), 0) << slurp(dir_ / "player.txt");
  EXPECT_EQ(node.wait(), 0) << slurp(dir_ / "planner.txt");
  // The listening planner rebuilt the same structure from the replayed reports.
  const auto cells = [](const std::string& csv) {
    std::set<std::string> s;
    std::istringstream in(csv);
    std::string line;
    std::getline(in, line);
    while (std::getline(in, line)) {
      std::istringstream fields(line);
      std::string step, t, x, y, z;
      std::getline(fields, step, ',');
      std::getline(fields, t, ',');
      std::getline(fields, x, ',');
      std::getline(fields, y, ',');
      std::getline(fields, z, ',');
      s.insert(x + " " + y + " " + z);
    }
    return s;
  };
  const std::set<std::string> built = cells(slurp(a / "placements.csv"));
  EXPECT_EQ(built.size(), 32u);
  EXPECT_EQ(cells(slurp(listener / "placements.csv")), built);
  const auto summary = nlohmann::json::parse(slurp(listener / "summary.json"));
  EXPECT_EQ(summary["complete"], true);
  EXPECT_EQ(summary["reports"]["received"], 32);
  EXPECT_EQ(summary["reports"]["conflict"], 0);
}

// DESIGN.md section 3 across processes: four reporters whose caches lag three site sets behind
// (`report --lag 3`) act on site sets older than the newest, as robots reading lagging caches
// do. With a lease, every site ever published stays outstanding until it is reported built and
// new sites are safe together with all of them (joint site safety, the default), so no order of
// the stale deposits can reach a dead state. Without one (the sequential protocol), a site of an
// old set is no longer protected and the same reporters drive the structure into a dead state.
//
// The vault, not the wall: on the one-thick wall a dead state needs two reporters to start the
// same row at two places (rows only grow at their ends, and the planner never promotes a cell
// above an empty one), which these reporters rarely do (about one run in ten). The vault's walls,
// roof and inner post have many rows and the hollow rule besides. Which site sets the planner
// publishes depends on how it batches the reports, that is on how the processes are scheduled,
// so a run does not repeat exactly: without a lease, 38 of 40 runs of this configuration reached
// a dead state (seeds 1 to 5, each 8 times, on the project's 2-core machine), so the second half
// tries up to 5 seeds and asks for one. With a lease none may ever be dead: two seeds.
TEST_F(PlannerProcessTest, LaggingReportersReachNoDeadStateUnderALeaseAndDoWithout) {
  const std::vector<int> lags = {3, 3, 3, 3};
  for (int seed : {1, 2}) {
    SCOPED_TRACE("--lease 30, seed " + std::to_string(seed));
    const LaggingRun run = runLagging("lease_" + std::to_string(seed), "vault", "30", seed, lags);
    ASSERT_EQ(run.planner, 0) << run.plannerOutput;
    ASSERT_TRUE(run.summary.is_object()) << run.plannerOutput;
    EXPECT_NE(run.plannerOutput.find("complete: 147 of 147 cubes"), std::string::npos)
        << run.plannerOutput;
    EXPECT_EQ(run.summary["complete"], true);
    EXPECT_EQ(run.summary["dead_state"], false);
    EXPECT_EQ(run.summary["lease"], 30.0);
    EXPECT_EQ(run.summary["site_safety"], "joint");
    // Every outstanding site is insertable with all the others filled: no stale deposit breaks
    // a rule. Every report named a site set that promoted its cell.
    EXPECT_EQ(run.summary["reports"]["conflict"], 0);
    EXPECT_EQ(run.summary["reports"]["off_site"], 0);
    for (std::size_t i = 0; i < lags.size(); ++i) {
      EXPECT_EQ(run.reporters[i], 0) << run.reporterOutputs[i];
      EXPECT_NE(run.reporterOutputs[i].find("the planner said complete"), std::string::npos)
          << run.reporterOutputs[i];
      EXPECT_GT(run.staleReports[i], 0) << run.reporterOutputs[i];
    }
    // The log's start status carries the lease: a replay re-plans every site set exactly.
    const fs::path check = dir_ / ("check_" + std::to_string(seed) + ".txt");
    EXPECT_EQ(runHere("replay --check " + run.log.string(), check.string()), 0) << slurp(check);
    EXPECT_NE(slurp(check).find("reproduced exactly"), std::string::npos) << slurp(check);
  }

  bool dead = false;
  for (int seed = 1; seed <= 5 && !dead; ++seed) {
    SCOPED_TRACE("--lease 0, seed " + std::to_string(seed));
    const LaggingRun run =
        runLagging("sequential_" + std::to_string(seed), "vault", "0", seed, lags);
    ASSERT_TRUE(run.planner == 0 || run.planner == 3) << run.plannerOutput;
    ASSERT_TRUE(run.summary.is_object()) << run.plannerOutput;
    EXPECT_EQ(run.summary["lease"], 0.0);
    EXPECT_EQ(run.summary["reports"]["off_site"], 0);
    EXPECT_GT(run.staleReports[0], 0) << run.reporterOutputs[0];
    if (run.planner != 3) continue;  // completed: this scheduling missed every trap
    dead = true;
    EXPECT_NE(run.plannerOutput.find("swarmbuild: planner: dead state: all 40 samples got stuck"),
              std::string::npos)
        << run.plannerOutput;
    EXPECT_EQ(run.summary["dead_state"], true);
    EXPECT_EQ(run.summary["complete"], false);
    EXPECT_LT(run.summary["placed"].get<int>(), 147);
    // The planner's stuck site set told every reporter (exit 3: the planner said stuck).
    for (std::size_t i = 0; i < lags.size(); ++i) {
      EXPECT_EQ(run.reporters[i], 3) << run.reporterOutputs[i];
    }
  }
  EXPECT_TRUE(dead) << "no dead state in 5 runs without a lease";
}

}  // namespace
