#include "apps/export_command.hpp"

#include "apps/run_directory.hpp"
#include "apps/run_outputs.hpp"
#include "maps/error.hpp"
#include "world/bus/event_log.hpp"
#include "world/view/log_export.hpp"

#include <fmt/format.h>

#include <cstdio>
#include <filesystem>
#include <sstream>

namespace swarmbuild {

namespace {

namespace fs = std::filesystem;

// The same file or directory, when both exist; else the same normal path.
bool samePlace(const fs::path& a, const fs::path& b) {
  std::error_code ec;
  if (fs::exists(a, ec) && fs::exists(b, ec)) return fs::equivalent(a, b, ec);
  return fs::weakly_canonical(a, ec) == fs::weakly_canonical(b, ec);
}

}  // namespace

int runExport(const ExportOptions& options) {
  if (options.format != "csv" && options.format != "jsonl") {
    throw Error(fmt::format("--format {}: expected csv or jsonl", options.format));
  }
  const fs::path run(options.run);
  const bool isDir = fs::is_directory(run);
  const fs::path log = isDir ? run / "events.lcm" : run;
  if (!fs::exists(log)) {
    throw Error(isDir ? fmt::format("{}: no events.lcm in this directory", options.run)
                      : fmt::format("{}: no such file", options.run));
  }
  const fs::path runDir = isDir                       ? run
                          : log.parent_path().empty() ? fs::path(".")
                                                      : log.parent_path();
  const fs::path out = options.out.empty() ? runDir / "export" : fs::path(options.out);
  if (samePlace(out, runDir)) {
    throw Error(fmt::format(
        "--out {}: is the run's own directory; an export directory holds export files only",
        out.string()));
  }

  // Everything is read and flattened before the directory is touched (--force clears it).
  const std::vector<LoggedEvent> events = readEventLog(log.string()).events;
  const LogExport exported = exportLog(events, log.string());
  for (const auto& [channel, count] : exported.skipped) {
    std::fprintf(stderr,
                 "swarmbuild: export: warning: %s: %lld events on channel %s skipped (not a "
                 "swarmbuild channel)\n",
                 log.string().c_str(), static_cast<long long>(count), channel.c_str());
  }

  openRunDirectory(out.string(), "export", 1);
  std::size_t rows = 0;
  for (const ExportTable& table : exported.tables) {
    std::ostringstream text;
    if (options.format == "csv") {
      writeCsv(table, text);
    } else {
      writeJsonLines(table, text);
    }
    writeFile(out / (table.name + "." + options.format), text.str());
    if (!table.channel.empty() && table.name.find('.') == std::string::npos) {
      rows += table.rows.size();
    }
  }
  fmt::print("swarmbuild export: {}: {} events, {} messages in {} tables, series of {} moments\n",
             log.string(), exported.events, rows, exported.tables.size() - 1,
             exported.tables.back().rows.size());
  fmt::print("outputs: {}/*.{}\n", out.string(), options.format);
  return 0;
}

}  // namespace swarmbuild
