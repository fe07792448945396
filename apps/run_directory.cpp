#include "apps/run_directory.hpp"

#include "apps/run_outputs.hpp"
#include "maps/error.hpp"
#include "planner/worker_pool.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <ctime>
#include <fstream>
#include <optional>
#include <set>
#include <sstream>

#ifndef SWARMBUILD_GIT_COMMIT
#define SWARMBUILD_GIT_COMMIT "unknown"
#endif

namespace swarmbuild {

namespace {

namespace fs = std::filesystem;

// The run this process opened: where, and the files there before it. Its manifest so far is
// runManifest().
struct OpenRun {
  fs::path dir;
  std::set<std::string> before;
};

std::vector<std::string>& commandLine() {
  static std::vector<std::string> words;
  return words;
}

std::optional<OpenRun>& openRun() {
  static std::optional<OpenRun> run;
  return run;
}

Json& runManifest() {
  static Json manifest;
  return manifest;
}

// UTC, ISO 8601 with milliseconds: "2026-12-17T18:36:44.123Z".
std::string utcNow() {
  const auto now = std::chrono::system_clock::now();
  const std::time_t seconds = std::chrono::system_clock::to_time_t(now);
  const auto millis =
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000;
  std::tm utc{};
  gmtime_r(&seconds, &utc);
  char text[32];
  std::strftime(text, sizeof(text), "%Y-%m-%dT%H:%M:%S", &utc);
  return fmt::format("{}.{:03}Z", text, millis);
}

std::string hostName() {
  char name[256] = {};
  if (gethostname(name, sizeof(name) - 1) != 0) return "";
  return name;
}

Json environmentValue(const char* name) {
  const char* value = std::getenv(name);
  return value ? Json(value) : Json(nullptr);
}

std::set<std::string> regularFiles(const fs::path& dir) {
  std::set<std::string> names;
  std::error_code ec;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    if (entry.is_regular_file()) names.insert(entry.path().filename().string());
  }
  return names;
}

// The outputs of an earlier run in `dir`: the known names present, and those its manifest lists.
std::vector<std::string> earlierOutputs(const fs::path& dir) {
  std::set<std::string> found;
  const std::set<std::string> present = regularFiles(dir);
  for (const std::string& name : runOutputNames()) {
    if (present.count(name) != 0) found.insert(name);
  }
  if (present.count("manifest.json") != 0) {
    std::ifstream in(dir / "manifest.json");
    const Json manifest = Json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (manifest.is_object() && manifest.contains("outputs") && manifest["outputs"].is_array()) {
      for (const Json& name : manifest["outputs"]) {
        // Only plain names in this directory: a damaged manifest cannot point elsewhere.
        if (name.is_string() && present.count(name.get<std::string>()) != 0 &&
            fs::path(name.get<std::string>()).filename() == fs::path(name.get<std::string>())) {
          found.insert(name.get<std::string>());
        }
      }
    }
  }
  return {found.begin(), found.end()};
}

void writeManifest(const fs::path& dir) {
  writeFile(dir / "manifest.json", runManifest().dump(2) + "\n");
}

}  // namespace

RunDirectoryOptions& runDirectoryOptions() {
  static RunDirectoryOptions options;
  return options;
}

void addRunDirectoryFlags(CLI::App& cmd) {
  RunDirectoryOptions& o = runDirectoryOptions();
  cmd.add_flag("--force", o.force,
               "Clear another run's outputs from --out first (else such a directory is refused)");
  cmd.add_flag("--validate-only", o.validateOnly,
               "Check the flags and maps, then exit (0: valid, 2: not) without running or "
               "writing anything");
}

void recordCommandLine(int argc, const char* const* argv) {
  commandLine().assign(argv, argv + argc);
}

const std::vector<std::string>& runOutputNames() {
  static const std::vector<std::string> names = {"manifest.json",  "summary.json", "events.lcm",
                                                 "placements.csv", "stages.csv",   "robots.csv",
                                                 "target.xyz",     "assembled.xyz"};
  return names;
}

std::string shellQuoted(const std::vector<std::string>& argv) {
  std::string line;
  for (const std::string& word : argv) {
    if (!line.empty()) line += ' ';
    const bool plain = !word.empty() && std::all_of(word.begin(), word.end(), [](char c) {
      return std::isalnum(static_cast<unsigned char>(c)) != 0 ||
             std::string_view("_./:=,+-@%").find(c) != std::string_view::npos;
    });
    if (plain) {
      line += word;
      continue;
    }
    line += '\'';
    for (char c : word) line += c == '\'' ? std::string("'\\''") : std::string(1, c);
    line += '\'';
  }
  return line;
}

fs::path openRunDirectory(const std::string& dir, std::string_view command, int threads) {
  const RunDirectoryOptions& o = runDirectoryOptions();
  if (o.validateOnly) throw ValidatedOnly{std::string(command)};
  fs::path out(dir);
  std::error_code ec;
  if (fs::is_directory(out, ec)) {
    const std::vector<std::string> earlier = earlierOutputs(out);
    if (!earlier.empty() && !o.force) {
      throw Error(fmt::format(
          "--out {}: holds another run's outputs ({}): pass --force to clear them, or choose "
          "another directory",
          dir, fmt::join(earlier, ", ")));
    }
    for (const std::string& name : earlier) {
      fs::remove(out / name, ec);
      if (ec) {
        throw Error(fmt::format("--out {}: cannot remove {} ({})", dir, name, ec.message()));
      }
    }
  }
  createOutputDirectory(dir);

  Json& m = runManifest();
  m = Json::object();
  m["command"] = command;
  m["command_line"] = shellQuoted(commandLine());
  m["argv"] = commandLine();
  m["swarmbuild"] = SWARMBUILD_VERSION;
  m["git_commit"] = SWARMBUILD_GIT_COMMIT;
  m["host"] = hostName();
  m["pid"] = static_cast<int64_t>(getpid());
  m["working_directory"] = fs::current_path(ec).string();
  m["threads"] = {{"requested", threads},
                  {"used", threads == 0 ? allowedCpus() : threads},
                  {"allowed_cpus", allowedCpus()}};
  m["slurm_job_id"] = environmentValue("SLURM_JOB_ID");
  m["start"] = utcNow();
  m["end"] = nullptr;
  m["exit_code"] = nullptr;
  m["outputs"] = Json::array();
  writeManifest(out);
  openRun().emplace(OpenRun{out, regularFiles(out)});
  return out;
}

void closeRunManifest(int exitCode) {
  std::optional<OpenRun>& run = openRun();
  if (!run) return;
  Json& m = runManifest();
  m["end"] = utcNow();
  m["exit_code"] = exitCode;
  Json outputs = Json::array();
  for (const std::string& name : regularFiles(run->dir)) {
    if (run->before.count(name) == 0 || name == "manifest.json") outputs.push_back(name);
  }
  m["outputs"] = outputs;
  try {
    writeManifest(run->dir);
  } catch (const Error& e) {
    std::fprintf(stderr, "swarmbuild: error: %s\n", e.what());
  }
  run.reset();
}

}  // namespace swarmbuild
