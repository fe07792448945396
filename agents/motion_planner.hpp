#pragma once

#include "agents/climbable_space.hpp"
#include "maps/cell.hpp"
#include "planner/config_fields.hpp"
#include "planner/random.hpp"

#include <cstdint>
#include <span>
#include <string_view>
#include <vector>

namespace swarmbuild {

/// Parameters of the robots' motion planner. Speeds are in cells per second.
struct MotionPlannerConfig {
  /// Bound on RRTConnect's loop iterations per plan (OMPL termination-condition evaluations),
  /// >= 1: plans stop by count, never by wall time, so that they repeat.
  uint32_t maxIterations = 5000;
  /// Longest motion RRTConnect adds to a tree at once, cells, > 0.
  double range = 2.0;
  double flatSpeed = 0.5;       ///< Along a step that keeps z, > 0.
  double climbUpSpeed = 0.2;    ///< Along a step to z + 1, > 0.
  double climbDownSpeed = 0.3;  ///< Along a step to z - 1, > 0.
  /// Run the grid search (routeExists) first and skip OMPL when no route exists.
  bool skipHopelessPlans = true;
  /// Shorten the route found, deterministically: straight free segments between its cells.
  bool shortcut = true;

  /// Throws Error naming the flag and value when out of range.
  void validate() const { validateFields(*this); }

  /// The field list (planner/config_fields.hpp).
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("motion-iterations", self.maxIterations,
            "Bound on OMPL's RRTConnect iterations per route", checks::atLeast(1, "at least 1"));
    v.field("motion-range", self.range, "Longest motion RRTConnect adds at once, cells",
            checks::kPositive);
    v.field("flat-speed", self.flatSpeed, "Speed along a level step, cells per second",
            checks::kPositive);
    v.field("climb-up-speed", self.climbUpSpeed, "Speed climbing one cell up, cells per second",
            checks::kPositive);
    v.field("climb-down-speed", self.climbDownSpeed,
            "Speed climbing one cell down, cells per second", checks::kPositive);
    v.field("skip-hopeless-plans", self.skipHopelessPlans,
            "Search the grid first and skip OMPL where no route exists");
    v.field("shortcut", self.shortcut, "Shorten each route found along straight free segments");
  }
};

/// How a plan ended: a value, as OMPL's PlannerStatus.
enum class MotionStatus {
  kExact,         ///< A route from start to goal (OMPL's EXACT_SOLUTION).
  kNoRoute,       ///< The grid search proves there is none (skipHopelessPlans): OMPL not run.
  kNotFound,      ///< OMPL found none within maxIterations (an approximate solution included).
  kInvalidStart,  ///< The start cell is not climbable.
  kInvalidGoal,   ///< The goal cell is not free.
};

std::string_view toString(MotionStatus status);

/// One trip's plan.
struct MotionPlan {
  MotionStatus status = MotionStatus::kNotFound;
  /// kExact: the route, start and goal included; consecutive cells are face neighbours and
  /// every cell is free (the moving robot's own start cell counts as free). Empty otherwise.
  std::vector<Cell> cells;
  double length = 0;           ///< Face steps along `cells`, cells.
  double travelSeconds = 0;    ///< Time to travel `cells` at the configured speeds, seconds.
  uint32_t iterations = 0;     ///< RRTConnect iterations used (0 when OMPL did not run).
  std::size_t pathStates = 0;  ///< States of OMPL's continuous path before conversion.
};

/// Travel time of a face-connected route, seconds: per step 1 / flatSpeed (same z),
/// 1 / climbUpSpeed (z + 1) or 1 / climbDownSpeed (z - 1).
double travelSeconds(std::span<const Cell> route, const MotionPlannerConfig& config);
/// The time of one step from `from` to the face neighbour `to`: 1 / the speed for its kind
/// (flat, climbing up, climbing down), seconds.
double stepSeconds(Cell from, Cell to, const MotionPlannerConfig& config);

/// Seeds OMPL's process-global generator (ompl::RNG::setSeed, with a 32-bit seed derived from
/// `seed`) and silences OMPL's logging below warnings (warnings and errors go to stderr, never
/// stdout). Only the first call in a process does anything (std::call_once); it must come
/// before any OMPL object exists, and MotionPlanner's constructor makes it with seed 1 if no
/// one did. Returns the OMPL seed in force. Routes never depend on it: see MotionPlanner.
uint32_t initOmplOnce(uint64_t seed);

/// The robots' motion planner: OMPL's RRTConnect over the climbable space, cell centres as
/// points of R^3. A state is valid when every cell holding it is free; a motion when every cell
/// the straight segment touches is free (isSegmentFree: exact voxel traversal, edges and corners
/// included, never OMPL's discrete sampling). Only EXACT_SOLUTION is accepted. The continuous
/// path becomes a face-connected route through the cells its segments touch (shortest such,
/// by breadth-first search), then is shortened by free straight segments.
///
/// Deterministic: the same space, start, goal and seed give the same plan, in any process and
/// any number of times in one. Samples come from our own generator (planner/random.hpp),
/// seeded per plan; the trees use linear nearest-neighbour search (OMPL's default GNAT draws
/// pivots from OMPL's global generator); no OMPL path simplifier (it draws from it too).
///
/// plan() is const and builds its OMPL objects per call: calls from several threads are safe
/// while no one changes the space.
class MotionPlanner {
 public:
  /// Throws Error for a bad config.
  explicit MotionPlanner(const MotionPlannerConfig& config = {});

  /// Plans a trip of the robot standing at `start` (or about to enter there) to `goal`. The
  /// robot at `start`, if any, is the one that moves: it does not block its own way.
  MotionPlan plan(const ClimbableSpace& space, Cell start, Cell goal, uint64_t seed) const;
  /// The same with the seed drawn from `rng` (one draw).
  MotionPlan plan(const ClimbableSpace& space, Cell start, Cell goal, Rng& rng) const {
    return plan(space, start, goal, rng.next());
  }

  const MotionPlannerConfig& config() const { return config_; }

 private:
  MotionPlannerConfig config_;
};

}  // namespace swarmbuild
