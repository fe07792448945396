// The planner node and a reporter as separate processes over udpm://, and lcm-logplayer
// replaying a log onto a bus where a planner node listens. All traffic stays inside a network
// namespace that the test creates (its own loopback, with the multicast route) and deletes;
// where namespaces are not permitted, the test is skipped.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <fcntl.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <csignal>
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

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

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
    dir_ = fs::temp_directory_path() /
           ("swarmbuild_process_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    namespace_ = std::make_unique<NetworkNamespace>();
    if (!namespace_->created()) {
      GTEST_SKIP() << "network namespaces are not permitted here (`ip netns add` failed: it "
                      "needs root or CAP_SYS_ADMIN); the multi-process udpm test needs one of "
                      "its own, so that no traffic leaves it";
    }
    ASSERT_TRUE(namespace_->ready()) << "could not set up loopback and the multicast route";
  }
  void TearDown() override {
    namespace_.reset();
    fs::remove_all(dir_);
  }

  int runHere(const std::string& args, const std::string& output = "/dev/null") {
    return shell(std::string(SWARMBUILD_BINARY) + " " + args, output);
  }

  fs::path dir_;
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

}  // namespace
