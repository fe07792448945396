#include "world/view/log_export.hpp"

#include "maps/error.hpp"
#include "planner/sequence_generator.hpp"
#include "world/bus/log_replay.hpp"
#include "world/bus/message_codec.hpp"
#include "world/bus/robot_traffic.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cctype>
#include <climits>
#include <cmath>
#include <ostream>
#include <type_traits>
#include <utility>

namespace swarmbuild {

namespace {

// The tables by name, in the order they were first asked for.
class Tables {
 public:
  ExportTable& get(const std::string& name, std::string_view channel) {
    const auto [it, added] = index_.emplace(name, tables_.size());
    if (added) tables_.push_back({name, std::string(channel), {}, {}});
    return tables_[it->second];
  }
  std::vector<ExportTable> take() { return std::move(tables_); }

 private:
  std::vector<ExportTable> tables_;
  std::map<std::string, std::size_t> index_;
};

// One row being written into the table `name`: its columns' names and values, in order. A
// header-only writer (`headerOnly`) fixes the table's columns and adds no row, so that a table
// has its header even when the log holds none of its messages.
class RowWriter {
 public:
  RowWriter(Tables& tables, std::string name, std::string_view channel, bool headerOnly)
      : tables_(tables), name_(std::move(name)), channel_(channel), headerOnly_(headerOnly) {}

  void integer(std::string_view name, int64_t v) { add(name, v); }
  void unsignedInteger(std::string_view name, uint64_t v) { add(name, v); }
  void number(std::string_view name, double v) { add(name, v); }
  void flag(std::string_view name, bool v) { add(name, v); }
  void text(std::string_view name, std::string_view v) { add(name, std::string(v)); }
  // A cell as three columns: x, y, z for `prefix` "", else PREFIX_x, ...
  void cell(std::string_view prefix, Cell c) {
    const std::string p = prefix.empty() ? "" : std::string(prefix) + "_";
    integer(p + "x", c.x);
    integer(p + "y", c.y);
    integer(p + "z", c.z);
  }

  // The list `field` of this row's message: a table NAME.FIELD with a row per element
  // (message, t, index, then what `each(element, writer)` writes).
  template <class T, class Each>
  void list(std::string_view field, const std::vector<T>& items, Each each) {
    const std::string child = name_ + "." + std::string(field);
    const std::size_t row = tables_.get(name_, channel_).rows.size();
    auto writeOne = [&](const T& item, std::size_t index, bool headerOnly) {
      RowWriter w(tables_, child, channel_, headerOnly);
      w.integer("message", static_cast<int64_t>(row));
      w.number("t", t_);
      w.integer("index", static_cast<int64_t>(index));
      each(item, w);
      w.finish();
    };
    if (tables_.get(child, channel_).columns.empty()) writeOne(T{}, 0, true);
    if (headerOnly_) return;
    for (std::size_t i = 0; i < items.size(); ++i) writeOne(items[i], i, false);
  }

  // Row-level time, for the rows of its lists.
  void setTime(double t) { t_ = t; }

  // Adds the row to its table (the first row, or a header-only writer, fixes the columns).
  void finish() {
    ExportTable& table = tables_.get(name_, channel_);
    if (table.columns.empty()) table.columns = names_;
    SWARMBUILD_DEMAND(table.columns == names_,
                      fmt::format("export: a row of {} has other columns than its header", name_));
    if (!headerOnly_) table.rows.push_back(std::move(values_));
  }

 private:
  void add(std::string_view name, ExportValue v) {
    names_.emplace_back(name);
    values_.push_back(std::move(v));
  }

  Tables& tables_;
  std::string name_;
  std::string_view channel_;
  bool headerOnly_;
  double t_ = 0;
  std::vector<std::string> names_;
  std::vector<ExportValue> values_;
};

std::string_view toString(TargetKind kind) {
  switch (kind) {
    case TargetKind::kRequest:
      return "request";
    case TargetKind::kInForce:
      return "in_force";
  }
  return "unknown";
}

std::string_view toString(FaultKind kind) {
  switch (kind) {
    case FaultKind::kRobotFailed:
      return "robot_failed";
    case FaultKind::kRobotRecovered:
      return "robot_recovered";
    case FaultKind::kDepositFailed:
      return "deposit_failed";
    case FaultKind::kMessageLost:
      return "message_lost";
    case FaultKind::kModuleFailed:
      return "module_failed";
    case FaultKind::kRobotStalled:
      return "robot_stalled";
    case FaultKind::kRobotAbandoned:
      return "robot_abandoned";
  }
  return "unknown";
}

// --- one flattener per message type, its fields in the order of its .lcm type ---
// A message type added to Message needs one here: the catch-all below stops the build until
// it has one, so that no channel exports without its fields.

template <class T>
void flatten(const T&, RowWriter&) {
  static_assert(!std::is_same_v<T, T>,
                "a message type without a flatten() in world/view/log_export.cpp: add one, so "
                "that `swarmbuild export` writes its fields");
}

void flatten(const PlacementReport& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.integer("seq", m.seq);
  w.integer("site_epoch", m.siteEpoch);
  w.cell("", m.cell);
  w.text("reporter", m.reporter);
}

void flatten(const SiteSet& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.integer("num_sites", static_cast<int64_t>(m.sites.size()));
  w.integer("epoch", m.epoch);
  w.unsignedInteger("seed", m.seed);
  w.integer("target_version", m.targetVersion);
  w.integer("assembled", m.assembled);
  w.integer("remaining", m.remaining);
  w.text("status", toString(m.status));
  w.integer("samples", m.samples);
  w.integer("failed_samples", m.failedSamples);
  w.integer("candidates", m.candidates);
  w.flag("estimate_valid", m.estimate.valid);
  w.number("estimate_expected", m.estimate.expected);
  w.number("estimate_normal_low", m.estimate.normalLow);
  w.number("estimate_normal_high", m.estimate.normalHigh);
  w.number("estimate_gamma_low", m.estimate.gammaLow);
  w.number("estimate_gamma_high", m.estimate.gammaHigh);
  w.list("sites", m.sites, [](const Candidate& c, RowWriter& s) {
    s.cell("", c.cell);
    s.integer("configuration", c.configuration);
    s.integer("count", c.count);
    s.number("mean_cost", c.count > 0 ? c.meanCost() : 0.0);
    s.number("total_cost", c.totalCost);
    s.number("total_cost_squared", c.totalCostSquared);
  });
}

void flatten(const PlannerStatus& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("state", toString(m.state));
  w.integer("epoch", m.epoch);
  w.integer("target_version", m.targetVersion);
  w.integer("target_cubes", m.targetCubes);
  w.integer("assembled", m.assembled);
  w.integer("remaining", m.remaining);
  w.integer("held", m.held);
  w.integer("off_target", m.offTarget);
  w.integer("samples", m.planner.samples);
  w.integer("sites", m.planner.sites);
  w.unsignedInteger("seed", m.seed);
  for (std::size_t k = 0; k < 3; ++k) {
    w.number(fmt::format("expected_{}", k + 1), m.rates.expected[k]);
  }
  w.integer("changes_accepted", m.changesAccepted);
  w.integer("changes_refused", m.changesRefused);
  ReportCounters::forEachCounter(
      m.reports, [&](std::string_view name, const int64_t& value, std::string_view) {
        w.integer(fmt::format("reports_{}", name), value);
      });
  w.text("node", m.node);
  w.text("target", m.target);
  w.text("heuristic", toString(m.planner.heuristic));
  w.text("rates", m.rates.name);
  w.text("detail", m.detail);
  w.text("site_safety", toString(m.planner.siteSafety));
  w.integer("lease", m.lease);
}

void writeCells(RowWriter& w, const std::vector<Cell>& cells) {
  w.integer("num_cells", static_cast<int64_t>(cells.size()));
  w.list("cells", cells, [](const Cell& c, RowWriter& s) { s.cell("", c); });
}

void flatten(const TargetChange& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("kind", toString(m.kind));
  w.integer("version", m.version);
  w.text("source", m.source);
  writeCells(w, m.cells);
}

void flatten(const RateUpdate& m, RowWriter& w) {
  w.integer("utime", m.utime);
  for (std::size_t k = 0; k < 3; ++k) {
    w.number(fmt::format("expected_{}", k + 1), m.rates.expected[k]);
  }
  w.text("name", m.rates.name);
}

void flatten(const Census& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("source", m.source);
  writeCells(w, m.cells);
}

void flatten(const RobotState& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("mode", robotModeName(m.mode));
  w.cell("position", m.position);
  w.flag("carrying", m.carrying);
  w.cell("goal", m.goal);
  w.integer("site_epoch", m.siteEpoch);
  w.integer("deposits", m.deposits);
  w.text("robot", m.robot);
}

void flatten(const RobotRoute& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("kind", m.kind == RobotRoute::Kind::kRoute ? "route" : "end");
  w.text("reason", routeReasonName(m.reason));
  w.flag("carrying", m.carrying);
  w.cell("goal", m.goal);
  w.text("robot", m.robot);
  w.integer("num_cells", static_cast<int64_t>(m.cells.size()));
  std::vector<std::pair<Cell, SimTime>> steps;
  for (std::size_t i = 0; i < m.cells.size(); ++i) {
    steps.emplace_back(m.cells[i], i < m.enterAt.size() ? m.enterAt[i] : SimTime{0});
  }
  w.list("cells", steps, [](const std::pair<Cell, SimTime>& step, RowWriter& s) {
    s.cell("", step.first);
    s.number("enter_at", toSeconds(step.second));
  });
}

void flatten(const FaultEvent& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("kind", toString(m.kind));
  w.cell("", m.cell);
  w.text("source", m.source);
  w.text("detail", m.detail);
}

void flatten(const PlacementAck& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("reporter", m.reporter);
  w.integer("seq", m.seq);
  w.cell("", m.cell);
  w.text("outcome", toString(m.outcome));
}

void flatten(const WorldRecord& m, RowWriter& w) {
  w.integer("utime", m.utime);
  w.text("world", toString(m.world));
}

// A default message of every type of Message, to give each channel's table its header.
template <std::size_t... I>
std::vector<Message> everyMessageType(std::index_sequence<I...>) {
  return {Message(std::in_place_index<I>)...};
}

// "SWARMBUILD_ROBOT_STATE" -> "robot_state".
std::string tableName(std::string_view channel) {
  constexpr std::string_view kPrefix = "SWARMBUILD_";
  if (channel.substr(0, kPrefix.size()) == kPrefix) channel.remove_prefix(kPrefix.size());
  std::string name(channel);
  for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return name;
}

// The modes of robotModeName(), in their order: 0, 1, 2, ... up to the first "unknown".
std::vector<RobotMode> robotModes() {
  std::vector<RobotMode> modes;
  for (int v = 0; v <= INT8_MAX; ++v) {
    const auto mode = static_cast<RobotMode>(v);
    if (std::string_view(robotModeName(mode)) == "unknown") break;
    modes.push_back(mode);
  }
  return modes;
}

// A mode's column: "robots_to_depot".
std::string modeColumn(RobotMode mode) {
  std::string name = fmt::format("robots_{}", robotModeName(mode));
  std::replace(name.begin(), name.end(), ' ', '_');
  return name;
}

ExportTable series(const std::vector<LoggedEvent>& events, const std::string& logName,
                   const std::vector<std::pair<SimTime, Message>>& robotMessages) {
  const std::vector<RobotMode> modes = robotModes();
  ExportTable table{
      "series", "", {"t", "cubes_built", "sites_outstanding", "robots", "robots_on_structure"}, {}};
  for (RobotMode mode : modes) table.columns.push_back(modeColumn(mode));

  ReplayOptions options;
  for (const LoggedEvent& e : events) {
    if (options.stops.empty() || options.stops.back() != e.timestamp) {
      options.stops.push_back(e.timestamp);
    }
  }
  // The log is in time order for replay; a log that is not stops at replay's error.
  std::sort(options.stops.begin(), options.stops.end());
  options.stops.erase(std::unique(options.stops.begin(), options.stops.end()), options.stops.end());
  options.until = options.stops.empty() ? SimTime{0} : options.stops.back();

  RobotTraffic traffic;  // the robots' states and routes taken so far
  std::size_t next = 0;
  options.onStop = [&](SimTime at, const PlannerNode& node) {
    for (; next < robotMessages.size() && robotMessages[next].first <= at; ++next) {
      traffic.take(robotMessages[next].second);
    }
    const std::vector<RobotState> robots = traffic.at(at);  // where the routes have them
    int64_t outstanding = 0;
    for (const Cell& c : node.outstanding()) {
      if (!node.state().isAssembled(c) && node.state().target().contains(c)) ++outstanding;
    }
    int64_t onStructure = 0;
    std::vector<int64_t> byMode(modes.size(), 0);
    for (const RobotState& state : robots) {
      if (state.position.z >= 1) ++onStructure;
      const auto it = std::find(modes.begin(), modes.end(), state.mode);
      if (it != modes.end()) ++byMode[static_cast<std::size_t>(it - modes.begin())];
    }
    std::vector<ExportValue> row = {toSeconds(at),
                                    static_cast<int64_t>(node.state().assembled().size()),
                                    outstanding, static_cast<int64_t>(robots.size()), onStructure};
    for (int64_t n : byMode) row.emplace_back(n);
    table.rows.push_back(std::move(row));
  };
  replayLog(events, logName, options);
  return table;
}

std::string csvField(const ExportValue& v) {
  return std::visit(
      [](const auto& x) -> std::string {
        using T = std::decay_t<decltype(x)>;
        if constexpr (std::is_same_v<T, bool>) {
          return x ? "true" : "false";
        } else if constexpr (std::is_same_v<T, std::string>) {
          if (x.find_first_of(",\"\r\n") == std::string::npos) return x;
          std::string quoted = "\"";
          for (char c : x) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
          return quoted + "\"";
        } else {
          return fmt::format("{}", x);  // the shortest text that reads back exactly
        }
      },
      v);
}

}  // namespace

LogExport exportLog(const std::vector<LoggedEvent>& events, const std::string& logName) {
  LogExport out;
  out.events = static_cast<int64_t>(events.size());
  Tables tables;
  // Every channel of the codec's table gets its table, header first.
  const std::vector<Message> types =
      everyMessageType(std::make_index_sequence<std::variant_size_v<Message>>{});
  for (std::string_view channel : swarmbuildChannels()) {
    const auto type = std::find_if(types.begin(), types.end(),
                                   [&](const Message& m) { return channelOf(m) == channel; });
    SWARMBUILD_DEMAND(type != types.end(),
                      fmt::format("export: channel {} carries no message type", channel));
    RowWriter w(tables, tableName(channel), channel, /*headerOnly=*/true);
    w.number("t", 0);
    w.integer("event", 0);
    std::visit([&](const auto& m) { flatten(m, w); }, *type);
    w.finish();
  }

  std::vector<std::pair<SimTime, Message>> robotMessages;  // states and routes
  for (const LoggedEvent& e : events) {
    if (!isSwarmbuildChannel(e.channel)) {
      ++out.skipped[e.channel];
      continue;
    }
    Message message;
    try {
      message = decodeMessage(e.channel, e.data);
    } catch (const Error& error) {
      throw Error(fmt::format("{}: event {} (byte {}) on {}: {}", logName, e.eventNumber, e.offset,
                              e.channel, error.what()));
    }
    if (std::holds_alternative<RobotState>(message) ||
        std::holds_alternative<RobotRoute>(message)) {
      robotMessages.emplace_back(e.timestamp, message);
    }
    RowWriter w(tables, tableName(e.channel), e.channel, /*headerOnly=*/false);
    w.setTime(toSeconds(e.timestamp));
    w.number("t", toSeconds(e.timestamp));
    w.integer("event", e.eventNumber);
    std::visit([&](const auto& m) { flatten(m, w); }, message);
    w.finish();
  }
  std::stable_sort(robotMessages.begin(), robotMessages.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  out.tables = tables.take();
  out.tables.push_back(series(events, logName, robotMessages));
  return out;
}

void writeCsv(const ExportTable& table, std::ostream& out) {
  std::string line;
  for (std::size_t i = 0; i < table.columns.size(); ++i) {
    if (i > 0) line += ',';
    line += table.columns[i];
  }
  out << line << '\n';
  for (const std::vector<ExportValue>& row : table.rows) {
    line.clear();
    for (std::size_t i = 0; i < row.size(); ++i) {
      if (i > 0) line += ',';
      line += csvField(row[i]);
    }
    out << line << '\n';
  }
}

void writeJsonLines(const ExportTable& table, std::ostream& out) {
  for (const std::vector<ExportValue>& row : table.rows) {
    nlohmann::ordered_json object = nlohmann::ordered_json::object();
    for (std::size_t i = 0; i < row.size(); ++i) {
      std::visit([&](const auto& x) { object[table.columns[i]] = x; }, row[i]);
    }
    out << object.dump() << '\n';
  }
}

}  // namespace swarmbuild
