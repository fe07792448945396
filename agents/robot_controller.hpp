#pragma once

#include "maps/cell.hpp"
#include "planner/sim_time.hpp"

#include <functional>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// A promoted site as a robot reads it from a cache it touches: the cell, and when the lease of
/// the site set that promoted it ends.
struct SiteSighting {
  Cell site;
  SimTime leaseEnd = 0;
};

/// What a robot's controller is told about the robot now (its proprioception).
struct RobotSenses {
  SimTime now = 0;
  Cell cell;              ///< Where it stands.
  SimTime tripStart = 0;  ///< When it left its depot with the cube it carries.
};

/// What a robot in a depot, holding a cube and about to leave, reads from the depot's patch of
/// substrate (agents/depot_patch.hpp): the caches and marks it touches there, nothing else.
struct DepotReading {
  SimTime now = 0;
  /// Sites promoted by the newest site set the patch's cache holds (the whole set, as the message
  /// carried it); 0 when it holds none whose lease still runs.
  int sitesPromoted = 0;
  int robotsOut = 0;     ///< Marks of robots that left this depot for a site and are not back.
  int explorersOut = 0;  ///< Marks of robots that left it to look for a site and are not back.
  int depots = 1;        ///< Depots laid out: this depot's share of the work is 1 / depots.
  Cell door;             ///< The depot's door, which tells the patches apart.
  /// How many times robots have written notes into the patch: the notes are the same as at an
  /// earlier reading with the same count, less those whose lease has ended since.
  uint64_t noteWrites = 0;
  /// Sites that robots back from their trips wrote into the patch, with their lease ends (only
  /// those whose lease still runs), latest lease end first. A view into the patch: valid until
  /// robots write notes into it again.
  std::span<const SiteSighting> notes;
};

/// What a carrying robot decides to do next.
struct RobotDecision {
  enum class Intent {
    kGoToSite,  ///< Head for the first of `sites` it can reach (a route to a free face of it).
    kExplore,   ///< Take a random step, then sense and ask again.
    kGoHome,    ///< Take the cube back to the nearest reachable depot and wait there.
  };
  Intent intent = Intent::kExplore;
  /// kGoToSite: the sites to try, best first. A site the world cannot route to is reported
  /// back with giveUp() before the next is tried; when none works the robot explores.
  std::vector<Cell> sites;
};

/// The behaviour of one robot, ARGoS-style (CCI_Controller::ControlStep): the robot senses what
/// it touches, the controller decides, the world carries it out (routes with OMPL, steps,
/// waits, deposits, backs off). One controller object per robot; the world calls it on the
/// run's thread only, in simulated time. A controller draws no random numbers: the world's
/// draws stay the same whichever controller runs. Implementations: makeController().
class RobotController {
 public:
  virtual ~RobotController() = default;
  /// The name makeController() knows it by.
  virtual std::string_view name() const = 0;
  /// A robot in a depot with a cube, about to leave, reads the depot's patch: how long to wait
  /// there first (0: leave now). The world asks again when the wait is over.
  virtual SimTime inDepot(const DepotReading& depot) = 0;
  /// The sites the robot remembers at `now` (lease running, not seen built): what it writes into
  /// its depot's patch when it comes back.
  virtual std::vector<SiteSighting> remembered(SimTime now) const = 0;
  /// Whether remembered(now) would hold a site (without listing them).
  virtual bool remembersAny(SimTime now) const = 0;
  /// Whether the robot goes home to the depot it left from (when it can reach it) rather than
  /// to the nearest one.
  virtual bool returnsToItsDepot() const = 0;
  /// The robot leaves a depot with a cube.
  virtual void beginTrip(const RobotSenses& senses) = 0;
  /// The caches the robot touches now hold `sightings`; `built(c)` tells whether the robot
  /// would see a cube at c (a site it knew of may have been filled meanwhile).
  virtual void sense(const RobotSenses& senses, std::span<const SiteSighting> sightings,
                     const std::function<bool(Cell)>& built) = 0;
  /// A carrying robot, standing still, chooses what to do.
  virtual RobotDecision decide(const RobotSenses& senses) = 0;
  /// While exploring: whether to stop and decide() now.
  virtual bool readyToDecide(const RobotSenses& senses) const = 0;
  /// `site` could not be used now (filled, no longer promoted, no free face, no route).
  virtual void giveUp(Cell site, const RobotSenses& senses) = 0;
  /// The robot put its cube at `site`.
  virtual void deposited(Cell site) = 0;
  /// Whether a random step should avoid `cell` (standing on a known site blocks a deposit).
  virtual bool keepsClear(Cell cell) const = 0;
};

/// Parameters of the controllers (seconds).
struct ControllerConfig {
  /// A robot that has not deposited this long after leaving its depot, while it knows of sites
  /// it cannot get to, takes its cube back (a crowd: going home thins it out).
  double tripPatienceSeconds = 300;
  double avoidSeconds = 20;  ///< How long a site given up on is passed over.
  int sitesPerDecision = 3;  ///< Sites tried (routes planned) per decision, at most.
  /// "waiting": robots out per promoted site, over all depots (each depot lets out its share).
  double robotsPerSite = 8;
  double depotWaitSeconds = 10;  ///< "waiting": a robot held in a depot looks again after this.
};

/// The controllers there are: "waiting" (as "nearest", and it waits in the depot while the
/// depot's marks say that its share of robots is out), "nearest" (the nearest site it knows of,
/// by lattice distance; it never waits in a depot) and "oldest" (the site it has known longest
/// and still believes open; never waits in a depot).
std::vector<std::string_view> controllerNames();
/// `name` if it is one of controllerNames(); throws Error naming the value and the names
/// accepted otherwise.
std::string parseControllerName(std::string_view name);
/// A new controller `name` (one of controllerNames()); throws Error naming the value and the
/// names accepted otherwise.
std::unique_ptr<RobotController> makeController(std::string_view name,
                                                const ControllerConfig& config);

}  // namespace swarmbuild
