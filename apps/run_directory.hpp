#pragma once

// A run's output directory: refused if it holds another run's outputs (unless --force clears
// them), never touched under --validate-only, and given a manifest.json that says how the run
// was made (command line, version, commit, host, CPUs, start and end times, exit code).

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// The flags every run command shares for its output directory.
struct RunDirectoryOptions {
  bool force = false;         ///< Clear another run's outputs from --out first.
  bool validateOnly = false;  ///< Check the flags and maps, then exit 0 without running.
};

/// The process's options: one run command runs per process. Set by the flags that
/// addRunDirectoryFlags() adds, read by openRunDirectory().
RunDirectoryOptions& runDirectoryOptions();

/// Adds --force and --validate-only to a run command.
void addRunDirectoryFlags(CLI::App& cmd);

/// Keeps the process's command line for the manifest. Call once, first thing in main().
void recordCommandLine(int argc, const char* const* argv);

/// Thrown by openRunDirectory() under --validate-only: every check before the run's first
/// output has passed, and nothing has been written. main() turns it into exit code 0.
struct ValidatedOnly {
  std::string command;
};

/// The files a run command may write into its directory; any of them there (or a manifest
/// naming others) means the directory holds another run's outputs.
const std::vector<std::string>& runOutputNames();

/// Opens `dir` for the outputs of one run of `command` whose sampling threads are `threads`
/// (0: the allowed CPUs): throws ValidatedOnly under --validate-only; throws Error naming
/// --out if `dir` holds another run's outputs, unless --force, which removes them; creates
/// it; writes manifest.json with the start (and no end yet). closeRunManifest() completes it.
std::filesystem::path openRunDirectory(const std::string& dir, std::string_view command,
                                       int threads);

/// After the command has returned `exitCode`: writes the end time, the exit code and the
/// files the run wrote into the manifest of the directory openRunDirectory() opened, if any.
/// A run killed before this has a manifest without an end: it did not finish.
void closeRunManifest(int exitCode);

/// `argv` as one line a POSIX shell reads back into the same words.
std::string shellQuoted(const std::vector<std::string>& argv);

}  // namespace swarmbuild
