#pragma once
// A test of the swarmbuild program as a process: a scratch directory of its own, the program
// run in it, and files written into it.
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

namespace swarmbuild::support {

class ProgramTest : public ::testing::Test {
 protected:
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

  ScratchDir scratch_;
  std::filesystem::path dir_;
};

}  // namespace swarmbuild::support
