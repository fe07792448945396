#pragma once
// A test of the swarmbuild program as a process: a scratch directory of its own, the program
// run in it, and files written into it.
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <string>

namespace swarmbuild::support {

class ProgramTest : public ::testing::Test {
 protected:
  /// The scratch directory is named after the test suite and the test, so that a suite with
  /// nothing else of its own is `using XxxTest = ProgramTest;`.
  ProgramTest()
      : ProgramTest(::testing::UnitTest::GetInstance()->current_test_info()->test_suite_name()) {}
  /// The scratch directory is named after `prefix` and the test.
  explicit ProgramTest(const std::string& prefix) : scratch_(prefix), dir_(scratch_.path()) {}

  /// `swarmbuild ARGS`, run in the scratch directory.
  ProgramResult run(const std::string& args) { return runProgram(args, dir_); }
  /// Writes `text` to the scratch directory's file `name`; returns its path.
  std::filesystem::path write(const std::string& name, const std::string& text) {
    std::filesystem::path p = dir_ / name;
    std::ofstream(p, std::ios::binary) << text;
    return p;
  }

  /// Runs `swarmbuild ARGS` and expects it to refuse its input as the program refuses bad
  /// input: exit code 2 and one line on stderr, "swarmbuild: error: ...", that names `what`.
  void expectBadInput(const std::string& args, const std::string& what) {
    const ProgramResult r = run(args);
    EXPECT_EQ(r.code, 2) << args << "\n" << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << args << "\n" << r.err;
    EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << r.err;
    EXPECT_EQ(r.err.rfind("swarmbuild: error: ", 0), 0u) << r.err;
  }

  ScratchDir scratch_;
  std::filesystem::path dir_;
};

}  // namespace swarmbuild::support
