#pragma once
// A run's event log as plain tables (`swarmbuild export`): one table per channel, one row per
// message, every field a column, and the run's time series, so that a log can be studied
// without LCM.

#include "world/bus/event_log.hpp"

#include <cstdint>
#include <iosfwd>
#include <map>
#include <string>
#include <variant>
#include <vector>

namespace swarmbuild {

/// One cell of an exported table.
using ExportValue = std::variant<int64_t, uint64_t, double, bool, std::string>;

/// A table: named columns, rows of as many values.
struct ExportTable {
  /// Its file's name without the extension: the channel's name without "SWARMBUILD_", in lower
  /// case ("sites" for SWARMBUILD_SITES); "sites.sites" for the list `sites` of its messages
  /// (one row per element); "series" for the time series.
  std::string name;
  std::string channel;  ///< The channel whose messages it holds; "" for the series.
  std::vector<std::string> columns;
  std::vector<std::vector<ExportValue>> rows;
};

/// What exportLog() made of a log.
struct LogExport {
  /// Every channel of the codec's table (swarmbuildChannels(), in its order, each with a
  /// header even when the log holds none of its messages), each followed by the tables of its
  /// lists; then the series.
  std::vector<ExportTable> tables;
  /// Events on channels that are not swarmbuild's (left out of the tables): count by channel.
  std::map<std::string, int64_t> skipped;
  int64_t events = 0;  ///< Events read, skipped ones included.
};

/// Flattens the events of a planner run's log (`logName` for error texts).
///
/// A channel table has one row per message, in log order: `t` (the event's simulated time,
/// seconds), `event` (its number in the log), then the message's fields in the order of its
/// .lcm type (a cell as x, y, z columns, prefixed with the field's name except for a message's
/// own `cell`; enums by name). A list of cells or sites becomes a table of its own with one row
/// per element: `message` (the row of its message in the channel table), `t`, `index` (in the
/// list), then the element's fields.
///
/// The series has one row per distinct event time, the run as it stood after every event up to
/// then (replayed as `swarmbuild replay --until t` would): `t`, `cubes_built` (cubes known to
/// the planner, those built at the start included), `sites_outstanding` (promoted, in the
/// target and not yet built), `robots` (robots that have logged a state), `robots_on_structure`
/// (those whose latest position is above the ground layer, z >= 1) and `robots_MODE` for each
/// mode of robotModeName(), spaces as underscores (robots whose latest state is in it).
///
/// Throws Error naming the log, the event and what is wrong for an undecodable message on a
/// swarmbuild channel, and replay's error for a log that is not a planner run.
LogExport exportLog(const std::vector<LoggedEvent>& events, const std::string& logName);

/// Writes `table` as CSV: a header line, then one line per row; numbers in the shortest form
/// that reads back exactly, booleans true/false, text quoted when it holds a comma, a quote or
/// a line break (RFC 4180).
void writeCsv(const ExportTable& table, std::ostream& out);

/// Writes `table` as JSON lines: one object per row, its keys the columns, in order.
void writeJsonLines(const ExportTable& table, std::ostream& out);

}  // namespace swarmbuild
