#pragma once

// The swarm's transport model as the files that implement it share it; runSwarm
// (agents/swarm.hpp) is the only way in from outside agents/. One class, Swarm, whose member
// functions live in the file named after what they do:
//   swarm.cpp           setup, the event loop's hooks (start, stop, finish), the messages
//                       between the structure and the planner, robots added, failed, logged
//   swarm_motion.cpp    a robot moving over the structure: routes, steps, waits, random steps
//   swarm_sites.cpp     a carrying robot and the promotion sites: what the caches it touches
//                       tell its controller, the controller's decisions, the deposit
//   swarm_depots.cpp    the depots: laid out on the rim, a robot leaving through its door, going
//                       home, and waiting inside
//   touched_caches.cpp  which caches a robot touches, and what they hold (TouchedCaches)

#include "agents/climbable_space.hpp"
#include "agents/depot_patch.hpp"
#include "agents/motion_planner.hpp"
#include "agents/robot_controller.hpp"
#include "agents/robot_log.hpp"
#include "agents/stall_rescue.hpp"
#include "agents/structure_caches.hpp"
#include "agents/swarm.hpp"
#include "agents/touched_caches.hpp"
#include "agents/work_area.hpp"
#include "maps/cell.hpp"
#include "planner/assembly_state.hpp"
#include "planner/random.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/planner_node.hpp"
#include "world/bus/planner_service.hpp"
#include "world/lossy_link.hpp"
#include "world/robot_population.hpp"
#include "world/transport_model.hpp"

#include <cstddef>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

namespace swarmbuild {

class EventLogWriter;

namespace swarm_internal {

/// What a robot of the swarm is doing.
enum class Mode { kInDepot, kToSite, kExploring, kReturning, kFailed };

/// A robot of the swarm, as the Swarm keeps it.
struct Robot {
  int id = 0;
  Mode mode = Mode::kInDepot;
  bool onLattice = false;
  bool carrying = false;
  Cell cell;
  int depot = 0;
  Cell site;  // the site it heads for (kToSite)
  int64_t siteEpoch = -1;
  std::vector<Cell> route;
  std::size_t routePos = 0;
  double waited = 0;
  SimTime enteredAt = 0;
  std::unique_ptr<RobotController> controller;        // its behaviour
  uint64_t actions = 0;                               // invalidates scheduled steps after a failure
  int fruitless = 0;                                  // trips in a row abandoned with the cube
  int leftFrom = -1;                                  // the depot of its last departure
  DepotPatch::Mark mark = DepotPatch::Mark::kToSite;  // the kind of mark it left
  int homeTries = 0;                                  // looks at its own busy door on this way home
  Rng rng{0};
  SwarmRobotRecord record;
};

/// The swarm as a transport model: robots that climb the structure along OMPL routes, caches
/// in the structure, a lossy link for reports and acknowledgements, and the planner node in a
/// PlannerService on an in-process LCM bus. Not thread safe.
class Swarm final : public TransportModel {
 public:
  /// Throws Error when the depots do not fit on the work area's rim.
  Swarm(const AssemblyState& state, SamplingPlanner planner, const SwarmConfig& config,
        uint64_t seed, EventLogWriter* log, const std::function<void(std::size_t)>& onProgress,
        MessageBus* robotBus);

  /// Runs the world until a stop reason holds; call once.
  SwarmRun run();

  void start() override;
  std::optional<StopReason> stopReason() override;
  void finish() override;

 private:
  // --- swarm.cpp: the run, the messages, the robots' lives. ---

  // A failed robot still standing in its cell (stalled, not yet carried off).
  bool deadOnLattice(const Robot& r) const;
  // Stalled robots standing in unfilled target cells: those cells can never be filled.
  int stalledInTarget() const;
  // Messages between the structure and the planner (over LCM, delayed and lossy).
  // Delivers the bus's messages to the planner, and lets it plan now, or, with a re-plan
  // window, at the window's end.
  void processBus();
  void plan();  // the planner plans if it needs to; the new site set reaches its subscribers
  // The planner gave cells up (a robot stays in one for good): the world's target follows, so
  // that the run completes with the rest (the caches' sites there are refused as off-target).
  void followTarget();
  // The planner's answer to a report still pending goes back over the report link.
  void onAck(const PlacementAck& ack);
  void scheduleRepublish();
  void addRobot();
  Robot& robot(int id) { return robots_[static_cast<std::size_t>(id)]; }
  // Schedules an action of a robot that still holds when it comes (not failed since).
  void later(int id, SimTime delay, std::function<void()> action);
  // Robot `id` has just failed (RobotPopulation counted it): what it leaves behind.
  void onFailure(int id);
  // Its state in the robot log (sent when it changed).
  void logState(const Robot& r, RobotMode mode);
  // A rescuer takes stalled robot `id` off the lattice (to a depot, where it stays dead).
  void carryOff(int id);
  RobotSenses senses(const Robot& r) const { return {world_.now(), r.cell, r.enteredAt}; }
  ControllerConfig controllerConfig() const;
  // Every robot's cell after the 1st, 2nd, 4th, 8th, ... deposit (SwarmRun::positionChecks).
  void recordPositions();

  // --- swarm_motion.cpp: moving over the structure. ---

  // Plans a route with OMPL and starts along it. False if there is none.
  bool travelTo(int id, Cell goal, RobotRoute::Reason why, Cell site = {});
  // One step along the route, or a wait for a robot in the way.
  void step(int id);
  // Picks up what the robot was doing after a blocked or changed route.
  void resume(int id);
  // At the end of its route: into its depot, or at its site.
  void arrived(int id);
  // One random step to a free neighbour (or a short wait if there is none), then `next`.
  void wander(int id, std::function<void()> next);

  // --- swarm_sites.cpp: a carrying robot and the promotion sites. ---

  // The robot reads the caches it touches and tells its controller what they hold.
  void touch(Robot& r);
  // A site it could not use (filled, not promoted any more, blocked, no route): its controller
  // passes over it for a while, so the robot in the way moves on, and a cache may promote it
  // again.
  void giveUp(Robot& r, Cell site);
  // A carrying robot: its controller decides; the world carries it out.
  void decide(int id);
  // A random step, then senses and asks its controller again.
  void explore(int id);
  // At its site: places the cube there, or gives the site up.
  void arrivedAtSite(int id);
  // Whether the freshest cache it touches still promotes its site and the rules allow it.
  bool depositAllowed(Robot& r);
  void deposit(int id);

  // --- swarm_depots.cpp: the depots. ---

  // Depots evenly spaced along the rim, each with its patch. Throws Error if they do not fit.
  void layOutDepots();
  // Leaves the depot with a cube when its controller lets it go and the exit cell is free.
  void enter(int id);
  // Heads for a depot whose cell it can reach now, or steps aside and tries again.
  void goHome(int id);
  // Back in its depot: the patch learns of it, and it waits to leave again.
  void arrivedHome(int id);
  // A robot stalled for good on `cell`: a depot whose door that is opens a new one, in the
  // nearest free rim cell that is no depot's door (its patch, the substrate under the door,
  // heard the fault). Without one free, the door stays held.
  void reopenDoor(Cell cell);

  SwarmConfig config_;
  uint64_t seed_;
  SwarmRun run_;
  ConstructionWorld world_;
  WorkArea area_;
  ClimbableSpace space_;
  MotionPlanner motion_;
  StructureCaches caches_;
  TouchedCaches touched_;
  LossyLink reportLink_;
  ReportSender reports_;
  RobotPopulation population_;
  MessageBus bus_;
  PlannerNode node_;
  PlannerService service_;
  StallRescue stalls_;
  EventLogWriter* log_;  // the planner's log, which also records robot failures
  RobotLog robotLog_;    // every robot's routes and states, into log_ and the live bus
  bool started_ = false;
  std::vector<Cell> depots_;
  std::vector<DepotPatch> patches_;  // one per depot, in the same order
  std::vector<Robot> robots_;
  std::unordered_map<std::string, ReportSender::Handle> pending_;
  SimTime lastDeposit_ = 0;
  bool replanScheduled_ = false;    // a re-plan waits for the end of its window
  int32_t worldTargetVersion_ = 0;  // the planner's target version the world holds
  SimTime lastPublication_ = 0;
  int64_t cacheMessages_ = 0;  // site-set deliveries to caches
  int64_t cacheMessagesLost_ = 0;
};

}  // namespace swarm_internal
}  // namespace swarmbuild
