// `swarmbuild swarm`: climbing robots building a target (agents/swarm), with its outputs.
#include "agents/swarm.hpp"
#include "apps/commands.hpp"
#include "apps/config_flags.hpp"
#include "apps/run_outputs.hpp"
#include "maps/shape_io.hpp"
#include "world/bus/event_log.hpp"
#include "world/bus/message_bus.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <numeric>
#include <sstream>

namespace swarmbuild {

namespace {

Json swarmConfigJson(const SwarmConfig& c) {
  Json json = fieldsJson(c);
  json["margin_in_force"] = c.marginInForce();
  return json;
}

}  // namespace

int runSwarmCommand(const SwarmOptions& options) {
  const PlanningOptions& o = options.planning;
  options.config.validate();
  // The live bus first: a bad URL is refused before anything is written.
  std::unique_ptr<MessageBus> live;
  if (!options.lcmUrl.empty()) live = std::make_unique<MessageBus>(options.lcmUrl);
  RunStart start = startRun(o, options.out, "swarm", options.quiet);
  const AttachmentRates& rates = start.rates;
  const AssemblyState& state = start.state;
  const std::size_t initiallyBuilt = start.initiallyBuilt;
  const std::filesystem::path& out = start.out;
  const SwarmRun run = runSwarm(
      state, SamplingPlanner(o.planner, rates), options.config, o.seed, &start.log,
      [&start](std::size_t assembled) { start.progress(assembled); }, live.get());
  const double wall = start.finish();

  writeFile(out / "placements.csv", depositsCsv(run.placements));
  std::string robots =
      "robot,trips,deposits,give_ups,retreats,replans,distance,busy_time,failure_time,"
      "depot_waits\n";
  for (std::size_t r = 0; r < run.robots.size(); ++r) {
    const SwarmRobotRecord& rec = run.robots[r];
    robots +=
        fmt::format("{},{},{},{},{},{},{:g},{:.3f},{},{}\n", r, rec.trips, rec.deposits,
                    rec.giveUps, rec.retreats, rec.replans, rec.distance, rec.busySeconds,
                    rec.failedAt < 0 ? std::string() : formatTime(rec.failedAt), rec.depotWaits);
  }
  writeFile(out / "robots.csv", robots);
  // The target itself, so that a run can be checked without the program (scripts/verify_run.py).
  std::ostringstream target;
  writeXyz(state.target(), target);
  writeFile(out / "target.xyz", target.str());

  const std::size_t placed = run.placements.size();
  const double total = toSeconds(run.totalTime);
  Json summary = transportRunSummary("swarm", start, run, wall);
  summary["robots"] = run.robots.size();
  summary["robots_failed"] =
      std::count_if(run.robots.begin(), run.robots.end(),
                    [](const SwarmRobotRecord& r) { return r.failedAt >= 0; });
  summary["max_robots_on_lattice"] = run.maxRobotsOnLattice;
  summary["depot_waits"] = run.depotWaits;
  // Utilisation: the share of the robots' time spent out on the work area (not in a depot).
  double busy = 0;
  int64_t trips = 0, giveUps = 0;
  for (const SwarmRobotRecord& r : run.robots) {
    busy += r.busySeconds;
    trips += r.trips;
    giveUps += r.giveUps;
  }
  summary["robot_utilisation"] = total > 0 && !run.robots.empty()
                                     ? busy / (total * static_cast<double>(run.robots.size()))
                                     : 0.0;
  summary["trips"] = trips;
  summary["give_ups"] = giveUps;
  summary["robots_rescued"] = run.robotsRescued;
  summary["depots"] = run.depots;
  summary["depot_doors_held"] = run.depotDoorsHeld;
  summary["depot_doors_moved"] = run.depotDoorsMoved;
  summary["unbuildable_cells"] = Json::array();
  for (const Cell& c : run.unbuildableCells) {
    summary["unbuildable_cells"].push_back(Json::array({c.x, c.y, c.z}));
  }
  summary["motion_plans"] = run.motionPlans;
  summary["motion_failures"] = run.motionFailures;
  summary["motion_not_found"] = run.motionNotFound;
  summary["motion_plan_time_ms"] = distributionJson(run.motionMillis);
  addPlannerParameters(summary, o.planner, rates, o.seed);
  summary["swarm"] = swarmConfigJson(options.config);
  writeFile(out / "summary.json", summary.dump(2) + "\n");

  fmt::print(
      "swarmbuild swarm: {} ({} cubes), {} robots ({} controller), {} depots, failure rate "
      "{:g}/h ({}), seed {}\n",
      state.target().source(), state.target().size(), options.config.robots,
      options.config.controller,
      options.config.depots == 0 ? std::string("auto") : std::to_string(options.config.depots),
      options.config.robotFailureRate, toString(options.config.failureMode), o.seed);
  fmt::print(
      "{}: {} of {} cubes placed in {:.1f} s simulated ({:.2f} s per cube), {:.2f} s wall "
      "({:.0f}x simulated time)\n",
      toString(run.stopReason), initiallyBuilt + placed, state.target().size(), total,
      placed > 0 ? total / static_cast<double>(placed) : 0.0, wall, wall > 0 ? total / wall : 0.0);
  if (!run.unbuildableCells.empty()) {
    std::string cells;
    for (const Cell& c : run.unbuildableCells) cells += " " + toString(c);
    fmt::print("unbuildable (robots stalled there for good):{}\n", cells);
  }
  fmt::print("dead states: {}, illegal placements: {}, messages: {} sent, {} lost\n",
             run.deadStates, run.invalidPlacements, run.messagesSent, run.messagesLost);
  fmt::print("outputs: {}/{{placements.csv,robots.csv,summary.json,events.lcm,target.xyz}}\n",
             out.string());
  if (run.deadStates > 0) {
    std::fprintf(stderr, "swarmbuild: dead state: %s\n", run.deadWitness.c_str());
    return 3;
  }
  return 0;
}

}  // namespace swarmbuild
