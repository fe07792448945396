// `swarmbuild export`: a run's log as tables. Every message a row (as many as `replay` counts),
// the values those the codec reads from the log, the series of cubes built ending at the cube
// count, robots by mode counted from the robot states logged, and bad input refused.
#include "world/view/log_export.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/program_test.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/message_codec.hpp"
#include "world/online_assembly.hpp"

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;

// A CSV file read back: its header and rows, fields unquoted (RFC 4180).
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::map<std::string, std::string>> rows;
};

std::vector<std::string> splitCsvLine(const std::string& line) {
  std::vector<std::string> fields(1);
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') {
        fields.back() += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        fields.back() += c;
      }
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  return fields;
}

Csv readCsv(const fs::path& path) {
  std::ifstream in(path);
  EXPECT_TRUE(in) << path;
  Csv csv;
  std::string line;
  if (!std::getline(in, line)) return csv;
  csv.columns = splitCsvLine(line);
  while (std::getline(in, line)) {
    const std::vector<std::string> fields = splitCsvLine(line);
    EXPECT_EQ(fields.size(), csv.columns.size()) << path << ": " << line;
    std::map<std::string, std::string> row;
    for (std::size_t i = 0; i < fields.size() && i < csv.columns.size(); ++i) {
      row[csv.columns[i]] = fields[i];
    }
    csv.rows.push_back(std::move(row));
  }
  return csv;
}

int64_t integer(const std::string& text) { return std::stoll(text); }
double number(const std::string& text) { return std::strtod(text.c_str(), nullptr); }

// The events on `channel`, decoded by the codec.
template <class T>
std::vector<std::pair<LoggedEvent, T>> messagesOn(const fs::path& log, std::string_view channel) {
  std::vector<std::pair<LoggedEvent, T>> out;
  for (const LoggedEvent& e : readEventLog(log.string()).events) {
    if (e.channel == channel) out.emplace_back(e, std::get<T>(decodeMessage(e.channel, e.data)));
  }
  return out;
}

class ExportTest : public support::ProgramTest {
 protected:
  ExportTest() : ProgramTest("export") {}

  // The path of `name` in the scratch directory.
  std::string at(const std::string& name) const { return (dir_ / name).string(); }

  // The events `replay` counts in a log.
  int64_t replayedEvents(const std::string& log) {
    const support::ProgramResult r = run("replay " + log);
    EXPECT_EQ(r.code, 0) << r.err;
    std::smatch m;
    EXPECT_TRUE(std::regex_search(r.out, m, std::regex(": (\\d+) events;"))) << r.out;
    return m.empty() ? -1 : std::stoll(m[1]);
  }

  // Checks the export of `runDir` against its log: a table per channel of the codec, as many
  // message rows as replay counts, the values of every placement and site as the codec reads
  // them, and the series ending at `cubes`.
  void checkExport(const std::string& runDir, int64_t cubes) {
    const support::ProgramResult r = run("export " + at(runDir));
    ASSERT_EQ(r.code, 0) << r.err;
    const fs::path out = dir_ / runDir / "export";
    EXPECT_TRUE(fs::exists(out / "manifest.json"));
    int64_t rows = 0;
    for (std::string_view channel : swarmbuildChannels()) {
      std::string name(channel.substr(std::string_view("SWARMBUILD_").size()));
      for (char& c : name) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
      const Csv table = readCsv(out / (name + ".csv"));
      ASSERT_GE(table.columns.size(), 3u) << name;
      EXPECT_EQ(table.columns[0], "t") << name;
      EXPECT_EQ(table.columns[1], "event") << name;
      EXPECT_EQ(table.columns[2], "utime") << name;
      rows += static_cast<int64_t>(table.rows.size());
    }
    const fs::path log = dir_ / runDir / "events.lcm";
    EXPECT_EQ(rows, replayedEvents(log.string()));

    const Csv placements = readCsv(out / "placement.csv");
    const auto reports = messagesOn<PlacementReport>(log, channels::kPlacement);
    ASSERT_EQ(placements.rows.size(), reports.size());
    for (std::size_t i = 0; i < reports.size(); ++i) {
      const auto& row = placements.rows[i];
      const auto& [event, m] = reports[i];
      EXPECT_EQ(number(row.at("t")), toSeconds(event.timestamp)) << i;
      EXPECT_EQ(integer(row.at("event")), event.eventNumber) << i;
      EXPECT_EQ(integer(row.at("utime")), m.utime) << i;
      EXPECT_EQ(row.at("reporter"), m.reporter) << i;
      EXPECT_EQ(integer(row.at("seq")), m.seq) << i;
      EXPECT_EQ(integer(row.at("site_epoch")), m.siteEpoch) << i;
      EXPECT_EQ(
          (Cell{static_cast<int>(integer(row.at("x"))), static_cast<int>(integer(row.at("y"))),
                static_cast<int>(integer(row.at("z")))}),
          m.cell)
          << i;
    }

    const Csv stages = readCsv(out / "sites.csv");
    const Csv sites = readCsv(out / "sites.sites.csv");
    const auto sets = messagesOn<SiteSet>(log, channels::kSites);
    ASSERT_EQ(stages.rows.size(), sets.size());
    std::size_t site = 0;
    for (std::size_t i = 0; i < sets.size(); ++i) {
      const SiteSet& m = sets[i].second;
      const auto& row = stages.rows[i];
      EXPECT_EQ(integer(row.at("epoch")), m.epoch) << i;
      EXPECT_EQ(std::stoull(row.at("seed")), m.seed) << i;
      EXPECT_EQ(row.at("status"), toString(m.status)) << i;
      EXPECT_EQ(integer(row.at("num_sites")), static_cast<int64_t>(m.sites.size())) << i;
      EXPECT_EQ(row.at("estimate_valid"), m.estimate.valid ? "true" : "false") << i;
      EXPECT_EQ(number(row.at("estimate_expected")), m.estimate.expected) << i;
      EXPECT_EQ(number(row.at("estimate_gamma_low")), m.estimate.gammaLow) << i;
      EXPECT_EQ(number(row.at("estimate_normal_high")), m.estimate.normalHigh) << i;
      for (std::size_t k = 0; k < m.sites.size(); ++k, ++site) {
        ASSERT_LT(site, sites.rows.size());
        const auto& s = sites.rows[site];
        const Candidate& c = m.sites[k];
        EXPECT_EQ(integer(s.at("message")), static_cast<int64_t>(i));
        EXPECT_EQ(integer(s.at("index")), static_cast<int64_t>(k));
        EXPECT_EQ(integer(s.at("x")), c.cell.x);
        EXPECT_EQ(integer(s.at("y")), c.cell.y);
        EXPECT_EQ(integer(s.at("z")), c.cell.z);
        EXPECT_EQ(integer(s.at("configuration")), c.configuration);
        EXPECT_EQ(integer(s.at("count")), c.count);
        EXPECT_EQ(number(s.at("total_cost")), c.totalCost);
        EXPECT_EQ(number(s.at("total_cost_squared")), c.totalCostSquared);
      }
    }
    EXPECT_EQ(site, sites.rows.size());

    const Csv series = readCsv(out / "series.csv");
    ASSERT_FALSE(series.rows.empty());
    EXPECT_EQ(integer(series.rows.back().at("cubes_built")), cubes);
    EXPECT_EQ(integer(series.rows.back().at("sites_outstanding")), 0);
    int64_t built = 0;
    for (const auto& row : series.rows) {
      EXPECT_GE(integer(row.at("cubes_built")), built);  // cubes are never removed
      built = integer(row.at("cubes_built"));
    }
  }
};

TEST_F(ExportTest, AnAssembleRunIsEveryMessageWithTheLogsValues) {
  ASSERT_EQ(run("assemble --shape wall --seed 2 -q --out " + at("a")).code, 0);
  checkExport("a", 32);
}

TEST_F(ExportTest, ASwarmRunIsEveryMessageWithTheLogsValues) {
  const support::ProgramResult r =
      run("swarm --shape wall --robots 6 --seed 3 -q --out " + at("s"));
  ASSERT_EQ(r.code, 0) << r.err;
  checkExport("s", 32);
}

TEST_F(ExportTest, JsonLinesHoldTheSameRows) {
  ASSERT_EQ(run("assemble --shape wall --seed 2 -q --out " + at("a")).code, 0);
  ASSERT_EQ(run("export " + at("a") + " --out " + at("csv")).code, 0);
  const support::ProgramResult r =
      run("export " + at("a/events.lcm") + " --format jsonl --out " + at("jsonl"));
  ASSERT_EQ(r.code, 0) << r.err;
  for (const char* name : {"placement", "sites", "sites.sites", "status", "series"}) {
    const Csv csv = readCsv(dir_ / "csv" / (std::string(name) + ".csv"));
    std::ifstream in(dir_ / "jsonl" / (std::string(name) + ".jsonl"));
    std::string line;
    std::size_t i = 0;
    for (; std::getline(in, line); ++i) {
      const nlohmann::ordered_json row = nlohmann::ordered_json::parse(line);
      ASSERT_LT(i, csv.rows.size()) << name;
      ASSERT_EQ(row.size(), csv.columns.size()) << name;
      std::size_t k = 0;
      for (const auto& [key, value] : row.items()) {
        EXPECT_EQ(key, csv.columns[k++]) << name;
        const std::string& text = csv.rows[i].at(key);
        if (value.is_string()) {
          EXPECT_EQ(value.get<std::string>(), text) << name << " " << key;
        } else if (value.is_boolean()) {
          EXPECT_EQ(value.get<bool>() ? "true" : "false", text) << name << " " << key;
        } else if (value.is_number_float()) {
          EXPECT_EQ(value.get<double>(), number(text)) << name << " " << key;
        } else {
          EXPECT_EQ(value.dump(), text) << name << " " << key;
        }
      }
    }
    EXPECT_EQ(i, csv.rows.size()) << name;
  }
}

// A wall assembled with the paper's arrivals, logged with robot states and a foreign channel's
// events among its messages, through the real EventLogWriter and codec.
TEST(LogExportTest, RobotsByModeAreCountedFromTheStatesLogged) {
  support::ScratchDir dir("export");
  const fs::path path = dir.path() / "events.lcm";
  const auto state = [](SimTime t, const char* name, RobotMode mode, Cell at) {
    RobotState s;
    s.utime = t;
    s.robot = name;
    s.mode = mode;
    s.position = at;
    return s;
  };
  const std::vector<RobotState> states = {
      state(fromSeconds(0.5), "r0", RobotMode::kIdle, {-3, 0, 0}),
      state(fromSeconds(0.5), "r1", RobotMode::kIdle, {-3, 1, 0}),
      state(fromSeconds(1.0), "r0", RobotMode::kCarrying, {0, 0, 1}),
      state(fromSeconds(2.0), "r1", RobotMode::kToDepot, {-1, 1, 0}),
      state(fromSeconds(3.0), "r0", RobotMode::kFailed, {0, 0, 2}),
      state(fromSeconds(3.0), "r2", RobotMode::kDepositing, {1, 0, 1}),
  };
  int64_t cubes = 0;
  {
    EventLogWriter log(path.string());
    std::size_t next = 0;
    AssemblyWatch watch;
    watch.onMessage = [&](SimTime t, const Message& m) {
      for (; next < states.size() && states[next].utime < t; ++next) {
        log.write(states[next].utime, Message{states[next]});
        log.write(states[next].utime, "OTHER_CHANNEL", std::vector<uint8_t>{1, 2, 3});
      }
      log.write(t, m);
    };
    GillespieArrivals arrivals;
    const AttachmentRates rates = AttachmentRates::experimental();
    PlannerConfig config;
    config.threads = 1;
    OnlineAssembly assembly(AssemblyState(loadBuiltinShape(*findBuiltinShape("wall"))),
                            SamplingPlanner(config, rates), rates, arrivals, 4);
    const AssemblyRun run = assembly.run(watch);
    ASSERT_TRUE(run.complete);
    ASSERT_GT(run.totalTime, fromSeconds(3.0));  // every state falls inside the run
    ASSERT_EQ(next, states.size());
    cubes = static_cast<int64_t>(run.placements.size());
  }
  const std::vector<LoggedEvent> events = readEventLog(path.string()).events;
  const LogExport dut = exportLog(events, path.string());
  EXPECT_EQ(dut.events, static_cast<int64_t>(events.size()));
  ASSERT_EQ(dut.skipped.size(), 1u);
  EXPECT_EQ(dut.skipped.at("OTHER_CHANNEL"), static_cast<int64_t>(states.size()));

  const ExportTable* robots = nullptr;
  const ExportTable* series = nullptr;
  for (const ExportTable& t : dut.tables) {
    if (t.name == "robot_state") robots = &t;
    if (t.name == "series") series = &t;
  }
  ASSERT_NE(robots, nullptr);
  ASSERT_NE(series, nullptr);
  ASSERT_EQ(robots->rows.size(), states.size());
  const auto column = [](const ExportTable& t, const std::string& name) {
    const auto it = std::find(t.columns.begin(), t.columns.end(), name);
    EXPECT_NE(it, t.columns.end()) << name;
    return static_cast<std::size_t>(it - t.columns.begin());
  };
  for (std::size_t i = 0; i < states.size(); ++i) {
    EXPECT_EQ(std::get<std::string>(robots->rows[i][column(*robots, "robot")]), states[i].robot);
    EXPECT_EQ(std::get<std::string>(robots->rows[i][column(*robots, "mode")]),
              robotModeName(states[i].mode));
    EXPECT_EQ(std::get<int64_t>(robots->rows[i][column(*robots, "position_z")]),
              states[i].position.z);
  }

  // Each robot's newest state at t: r0 idle, r1 idle (0.5 s); r0 carrying on the structure
  // (1 s); r1 to depot (2 s); r0 failed on the structure, r2 depositing on it (3 s).
  struct Expected {
    double from;
    int64_t robots, onStructure, idle, toDepot, carrying, depositing, failed;
  };
  const std::vector<Expected> expected = {{0.0, 0, 0, 0, 0, 0, 0, 0},
                                          {0.5, 2, 0, 2, 0, 0, 0, 0},
                                          {1.0, 2, 1, 1, 0, 1, 0, 0},
                                          {2.0, 2, 1, 0, 1, 1, 0, 0},
                                          {3.0, 3, 2, 0, 1, 0, 1, 1}};
  double last = -1;
  for (const std::vector<ExportValue>& row : series->rows) {
    const double t = std::get<double>(row[column(*series, "t")]);
    EXPECT_GT(t, last);  // one row per distinct time
    last = t;
    std::size_t e = 0;
    while (e + 1 < expected.size() && expected[e + 1].from <= t) ++e;
    const Expected& x = expected[e];
    const auto at = [&](const char* name) { return std::get<int64_t>(row[column(*series, name)]); };
    EXPECT_EQ(at("robots"), x.robots) << t;
    EXPECT_EQ(at("robots_on_structure"), x.onStructure) << t;
    EXPECT_EQ(at("robots_idle"), x.idle) << t;
    EXPECT_EQ(at("robots_to_depot"), x.toDepot) << t;
    EXPECT_EQ(at("robots_carrying"), x.carrying) << t;
    EXPECT_EQ(at("robots_depositing"), x.depositing) << t;
    EXPECT_EQ(at("robots_failed"), x.failed) << t;
  }
  EXPECT_EQ(std::get<int64_t>(series->rows.back()[column(*series, "cubes_built")]), cubes);
}

TEST_F(ExportTest, BadInputIsOneLineAndExitTwo) {
  ASSERT_EQ(run("assemble --shape wall --seed 2 -q --out " + at("a")).code, 0);
  const std::string a = at("a");
  expectBadInput("export " + at("nothing"), "nothing: no such file");
  fs::create_directories(dir_ / "empty");
  expectBadInput("export " + at("empty"), "empty: no events.lcm in this directory");
  expectBadInput("export " + a + " --format xml", "--format xml: expected csv or jsonl");
  expectBadInput("export " + a + " --out " + a, "is the run's own directory");
  expectBadInput("export " + a + "/events.lcm --out " + a + "/.", "is the run's own directory");
  write("file", "x");
  expectBadInput("export " + a + " --out " + at("file/x"), "file/x: cannot create the directory");

  // A damaged log: bytes that are no LCM event log; a message the codec refuses.
  write("junk.lcm", "not an event log at all");
  expectBadInput("export " + at("junk.lcm") + " --out " + at("j"), "junk.lcm");
  {
    EventLogWriter log((dir_ / "bad.lcm").string());
    log.write(0, channels::kPlacement, std::vector<uint8_t>{1, 2, 3, 4, 5, 6, 7, 8, 9});
  }
  expectBadInput("export " + at("bad.lcm") + " --out " + at("b"),
                 "bad.lcm: event 0 (byte 0) on SWARMBUILD_PLACEMENT");
  EXPECT_FALSE(fs::exists(dir_ / "b"));  // nothing written for a log that cannot be read

  // An export directory is a run directory: a second export into it needs --force.
  ASSERT_EQ(run("export " + a).code, 0);
  expectBadInput("export " + a, "holds another run's outputs");
  EXPECT_EQ(run("export " + a + " --force").code, 0);
}

}  // namespace
}  // namespace swarmbuild
