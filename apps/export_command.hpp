#pragma once

#include <string>

namespace swarmbuild {

/// `swarmbuild export RUN [--format csv|jsonl] [--out DIR]`: a run's event log as one table
/// per channel and its time series (world/view/log_export.hpp), one file each.
struct ExportOptions {
  std::string run;             ///< A run's directory or its events.lcm.
  std::string format = "csv";  ///< "csv" or "jsonl".
  std::string out;             ///< The directory to write; "": export/ beside the log.
};

/// Runs the export. The output directory is a run directory of its own (manifest.json,
/// refused if it holds another run's outputs unless --force) and never the run's own.
int runExport(const ExportOptions& options);

}  // namespace swarmbuild
