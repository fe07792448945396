#include "world/view/run_snapshot.hpp"

#include "maps/error.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/log_replay.hpp"
#include "world/bus/message_codec.hpp"

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

namespace swarmbuild {

namespace {

namespace fs = std::filesystem;

// The command a run's summary.json names, if the log sits in a run's directory.
std::string commandFromSummary(const fs::path& dir) {
  std::ifstream in(dir / "summary.json");
  if (!in) return {};
  const nlohmann::json summary = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (summary.is_object() && summary.contains("command") && summary["command"].is_string()) {
    return summary["command"].get<std::string>();
  }
  return {};
}

}  // namespace

std::size_t RunSnapshot::activeRobots() const {
  return static_cast<std::size_t>(std::count_if(
      robots.begin(), robots.end(), [](const auto& r) { return r.mode != RobotMode::kFailed; }));
}

RunSnapshot snapshotAt(const std::string& run, std::optional<double> atSeconds) {
  const fs::path path(run);
  const bool isDir = fs::is_directory(path);
  const fs::path logPath = isDir ? path / "events.lcm" : path;
  if (!fs::exists(logPath)) {
    throw Error(isDir ? fmt::format("{}: no events.lcm in this directory", run)
                      : fmt::format("{}: no such file", run));
  }
  RunSnapshot snap;
  snap.log = logPath.string();
  const EventLogContents contents = readEventLog(snap.log);
  if (contents.events.empty()) throw Error(fmt::format("{}: the log holds no events", snap.log));
  snap.end = contents.events.back().timestamp;
  for (const LoggedEvent& e : contents.events) snap.end = std::max(snap.end, e.timestamp);

  snap.at = snap.end;
  if (atSeconds) {
    if (!(*atSeconds >= 0)) {
      throw Error(fmt::format("--at {}: expected a simulated time >= 0 seconds", *atSeconds));
    }
    const SimTime at = fromSeconds(*atSeconds);
    if (at > snap.end) {
      throw Error(fmt::format("--at {}: past the end of the run ({} s simulated, {})", *atSeconds,
                              toSeconds(snap.end), snap.log));
    }
    snap.at = at;
  }

  ReplayOptions options;
  options.until = snap.at;
  const LogReplay replay = replayLog(contents.events, snap.log, options);
  const PlannerNode& node = *replay.node;
  snap.command = isDir ? commandFromSummary(path) : std::string();
  if (snap.command.empty()) snap.command = node.name();
  snap.shape = node.state().target().source();
  snap.target = node.state().target().cells();
  std::sort(snap.target.begin(), snap.target.end());

  std::map<Cell, SimTime> placedAt;
  for (const PlacementRecord& p : node.history().placements) placedAt.emplace(p.cell, p.t);
  std::vector<RunSnapshot::Built> initial, placed;
  for (const Cell& c : node.state().assembled()) {
    const auto it = placedAt.find(c);
    if (it == placedAt.end()) {
      initial.push_back({c, 0, true});
    } else {
      placed.push_back({c, it->second, false});
    }
  }
  std::stable_sort(placed.begin(), placed.end(),
                   [](const auto& a, const auto& b) { return a.t < b.t; });
  snap.built = std::move(initial);
  snap.built.insert(snap.built.end(), placed.begin(), placed.end());

  for (const Cell& c : node.outstanding()) {
    if (!node.state().isAssembled(c) && node.state().target().contains(c)) snap.sites.push_back(c);
  }

  // Robots: each one's newest state up to the moment.
  std::map<std::string, RobotState> robots;
  for (const LoggedEvent& e : contents.events) {
    if (e.timestamp > snap.at || e.channel != channels::kRobotState) continue;
    try {
      RobotState state = std::get<RobotState>(decodeMessage(e.channel, e.data));
      robots[state.robot] = std::move(state);
    } catch (const Error& error) {
      throw Error(fmt::format("{}: event {} (byte {}) on {}: {}", snap.log, e.eventNumber, e.offset,
                              e.channel, error.what()));
    }
  }
  for (auto& [name, state] : robots) snap.robots.push_back(std::move(state));
  return snap;
}

}  // namespace swarmbuild
