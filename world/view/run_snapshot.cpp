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

RunLog::RunLog(const std::string& run) {
  const fs::path path(run);
  const bool isDir = fs::is_directory(path);
  const fs::path logPath = isDir ? path / "events.lcm" : path;
  if (!fs::exists(logPath)) {
    throw Error(isDir ? fmt::format("{}: no events.lcm in this directory", run)
                      : fmt::format("{}: no such file", run));
  }
  path_ = logPath.string();
  events_ = readEventLog(path_).events;
  if (events_.empty()) throw Error(fmt::format("{}: the log holds no events", path_));
  for (const LoggedEvent& e : events_) end_ = std::max(end_, e.timestamp);
  if (isDir) command_ = commandFromSummary(path);
}

RunSnapshot RunLog::at(std::optional<double> seconds) const {
  SimTime t = end_;
  if (seconds) {
    if (!(*seconds >= 0)) {
      throw Error(fmt::format("--at {}: expected a simulated time >= 0 seconds", *seconds));
    }
    t = fromSeconds(*seconds);
    if (t > end_) {
      throw Error(fmt::format("--at {}: past the end of the run ({} s simulated, {})", *seconds,
                              toSeconds(end_), path_));
    }
  }
  return at(std::vector<SimTime>{t}).front();
}

std::vector<RunSnapshot> RunLog::at(const std::vector<SimTime>& times) const {
  std::vector<RunSnapshot> out;
  RobotTraffic robots;  // the robots' states and routes so far
  std::size_t robotEvent = 0;
  ReplayOptions options;
  options.stops = times;
  options.until = times.empty() ? SimTime{0} : times.back();
  options.onStop = [&](SimTime at, const PlannerNode& node) {
    RunSnapshot snap;
    snap.log = path_;
    snap.command = command_.empty() ? node.name() : command_;
    snap.at = at;
    snap.end = end_;
    snap.shape = node.state().target().source();
    snap.target = node.state().target().cells();
    std::sort(snap.target.begin(), snap.target.end());

    std::map<Cell, SimTime> placedAt;
    for (const PlacementRecord& p : node.history().placements) placedAt.emplace(p.cell, p.t);
    std::vector<RunSnapshot::Built> placed;
    for (const Cell& c : node.state().assembled()) {
      const auto it = placedAt.find(c);
      if (it == placedAt.end()) {
        snap.built.push_back({c, 0, true});
      } else {
        placed.push_back({c, it->second, false});
      }
    }
    std::stable_sort(placed.begin(), placed.end(),
                     [](const auto& a, const auto& b) { return a.t < b.t; });
    snap.built.insert(snap.built.end(), placed.begin(), placed.end());
    for (const Cell& c : node.outstanding()) {
      if (!node.state().isAssembled(c) && node.state().target().contains(c)) {
        snap.sites.push_back(c);
      }
    }

    // Robots: the states logged up to this moment (the log is in time order).
    for (; robotEvent < events_.size() && events_[robotEvent].timestamp <= at; ++robotEvent) {
      const LoggedEvent& e = events_[robotEvent];
      if (e.channel != channels::kRobotState && e.channel != channels::kRobotRoute) continue;
      try {
        robots.take(decodeMessage(e.channel, e.data));
      } catch (const Error& error) {
        throw Error(fmt::format("{}: event {} (byte {}) on {}: {}", path_, e.eventNumber, e.offset,
                                e.channel, error.what()));
      }
    }
    snap.robots = robots.at(at);
    snap.depots = robots.depots();
    out.push_back(std::move(snap));
  };
  replayLog(events_, path_, options);
  return out;
}

RunSnapshot snapshotAt(const std::string& run, std::optional<double> atSeconds) {
  return RunLog(run).at(atSeconds);
}

}  // namespace swarmbuild
