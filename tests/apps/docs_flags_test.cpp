// Every flag the README and docs/ name exists: a flag on a line that runs `swarmbuild CMD` is
// accepted by CMD (as its --help lists it); any other flag is accepted by some command, or
// belongs to one of the project's scripts or to a named outside tool.
#include "agents/swarm.hpp"
#include "apps/view_command.hpp"
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"
#include "world/async_assembly.hpp"
#include "world/tank/attraction_trials.hpp"
#include "world/view/view_config.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using swarmbuild::support::runProgram;
using swarmbuild::support::slurp;

// Flags of outside tools the docs show in use (cmake --build, lcm-logplayer --speed).
const std::set<std::string> kOutsideTools = {"--build", "--speed", "--output-on-failure",
                                             "--version", "--help"};

std::set<std::string> flagsIn(const std::string& text) {
  static const std::regex kFlag(R"((?:^|[^A-Za-z0-9_-])(--[a-z][a-z0-9-]*))");
  std::set<std::string> out;
  for (auto it = std::sregex_iterator(text.begin(), text.end(), kFlag);
       it != std::sregex_iterator(); ++it) {
    out.insert((*it)[1]);
  }
  return out;
}

class DocsFlagsTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // The commands, as the program's --help lists them (the lines under "Subcommands:").
    const auto help = runProgram("--help", dir_);
    ASSERT_EQ(help.code, 0) << help.err;
    std::istringstream lines(help.out.substr(help.out.find("Subcommands:")));
    std::string line;
    std::getline(lines, line);
    static const std::regex kCommandLine(R"(^  ([a-z][a-z-]*)\s)");
    while (std::getline(lines, line)) {
      std::smatch m;
      if (std::regex_search(line, m, kCommandLine)) commands_.push_back(m[1]);
    }
    ASSERT_GE(commands_.size(), 10u) << help.out;
    std::string alternatives;
    for (const std::string& c : commands_) alternatives += (alternatives.empty() ? "" : "|") + c;
    run_ = std::regex("swarmbuild (" + alternatives + ")\\b");
    for (const std::string& cmd : commands_) {
      const auto r = runProgram(cmd + " --help", dir_);
      ASSERT_EQ(r.code, 0) << cmd << ": " << r.err;
      accepted_[cmd] = flagsIn(r.out);
      ASSERT_GT(accepted_[cmd].size(), 1u) << cmd;
    }
    for (const auto& entry : fs::directory_iterator(fs::path(SWARMBUILD_SOURCE_DIR) / "scripts")) {
      scripts_ += slurp(entry.path());
    }
  }

  bool anyCommandAccepts(const std::string& flag) const {
    for (const auto& [cmd, flags] : accepted_) {
      if (flags.count(flag)) return true;
    }
    return false;
  }

  swarmbuild::support::ScratchDir scratch_{"docs_flags"};
  fs::path dir_ = scratch_.path();
  std::vector<std::string> commands_;
  std::regex run_;
  std::map<std::string, std::set<std::string>> accepted_;
  std::string scripts_;  // every script's text: where a script's own flags are defined
};

TEST_F(DocsFlagsTest, EveryFlagTheDocsNameIsAccepted) {
  std::vector<fs::path> docs = {fs::path(SWARMBUILD_SOURCE_DIR) / "README.md"};
  for (const auto& entry : fs::directory_iterator(fs::path(SWARMBUILD_SOURCE_DIR) / "docs")) {
    if (entry.path().extension() == ".md") docs.push_back(entry.path());
  }
  int checked = 0, perCommand = 0;
  for (const fs::path& doc : docs) {
    std::istringstream lines(slurp(doc));
    std::string line;
    int number = 0;
    while (std::getline(lines, line)) {
      ++number;
      const std::string where = doc.filename().string() + ":" + std::to_string(number);
      std::smatch run;
      if (std::regex_search(line, run, run_)) {
        // The flags after `swarmbuild CMD`, up to the end of that cell of a table.
        std::string rest = run.suffix().str();
        rest = rest.substr(0, rest.find(" | "));
        for (const std::string& flag : flagsIn(rest)) {
          EXPECT_TRUE(accepted_.at(run[1]).count(flag))
              << where << ": `swarmbuild " << run[1] << "` does not accept " << flag;
          ++perCommand;
        }
        line = run.prefix().str();
      }
      for (const std::string& flag : flagsIn(line)) {
        const bool known = anyCommandAccepts(flag) || kOutsideTools.count(flag) ||
                           scripts_.find(flag) != std::string::npos;
        EXPECT_TRUE(known) << where << ": " << flag
                           << " is accepted by no command, script or named tool";
        ++checked;
      }
    }
  }
  // The test reads something: the README alone names dozens of flags.
  EXPECT_GT(perCommand, 40);
  EXPECT_GT(checked, 20);
}

TEST_F(DocsFlagsTest, EveryFieldOfEveryConfigIsAFlagOfItsCommand) {
  using swarmbuild::fieldNames;
  const auto expectFlags = [&](const std::string& cmd, const std::vector<std::string>& names) {
    for (const std::string& name : names) {
      EXPECT_TRUE(accepted_.at(cmd).count("--" + name)) << cmd << " lacks --" << name;
    }
  };
  expectFlags("swarm", fieldNames<swarmbuild::SwarmConfig>());
  expectFlags("async", fieldNames<swarmbuild::AsyncConfig>());
  expectFlags("render", fieldNames<swarmbuild::ViewConfig>());
  expectFlags("animate", fieldNames<swarmbuild::ViewConfig>());
  expectFlags("animate", fieldNames<swarmbuild::AnimateConfig>());
  expectFlags("tank", fieldNames<swarmbuild::tank::AttractionConfig>());
  for (const char* cmd : {"assemble", "async", "swarm", "plan", "planner"}) {
    expectFlags(cmd, fieldNames<swarmbuild::PlannerConfig>());
  }
  EXPECT_GE(fieldNames<swarmbuild::SwarmConfig>().size(), 32u);
}

TEST_F(DocsFlagsTest, TheCheckCanFail) {
  EXPECT_FALSE(anyCommandAccepts("--pickup-tme"));
  EXPECT_TRUE(accepted_.at("swarm").count("--pickup-time"));
  EXPECT_FALSE(accepted_.at("async").count("--pickup-time"));
}

}  // namespace
