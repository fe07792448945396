#pragma once
// The swarmbuild program as a test runs it: a real process, its exit code, its stdout and
// stderr, and the files it writes. SWARMBUILD_BINARY is set by tests/CMakeLists.txt.
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

namespace swarmbuild::support {

/// What one run of the program gave.
struct ProgramResult {
  int code = -1;  ///< The exit status; -1 if the process did not exit normally.
  std::string out;
  std::string err;
};

/// A whole file's bytes ("" if it cannot be read).
inline std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

/// Runs `swarmbuild ARGS` with no standard input; its output goes through files in `scratch`.
inline ProgramResult runProgram(const std::string& args, const std::filesystem::path& scratch) {
  const std::filesystem::path out = scratch / "stdout.txt", err = scratch / "stderr.txt";
  const std::string command = std::string(SWARMBUILD_BINARY) + " " + args + " >" + out.string() +
                              " 2>" + err.string() + " </dev/null";
  const int status = std::system(command.c_str());
  ProgramResult r;
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = slurp(out);
  r.err = slurp(err);
  return r;
}

}  // namespace swarmbuild::support
