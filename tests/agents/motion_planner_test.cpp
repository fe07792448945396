// The robots' motion planner (OMPL RRTConnect with our exact motion check): routes on random
// small structures are face-connected, start and end right and use free cells only; no route
// when the grid search proves there is none; a route in most trials when there is one; the
// same plan for the same seed, also within one process; travel times; config errors.
#include "agents/motion_planner.hpp"
#include "tests/support/validation.hpp"

#include "agents/climbable_space.hpp"
#include "agents/work_area.hpp"
#include "maps/error.hpp"
#include "planner/random.hpp"
#include "tests/support/random_shapes.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

// A random structure, a few robots, a start on the work area's rim and a goal next to the
// structure.
struct Trip {
  explicit Trip(uint64_t seed) : rng(seed) {
    const ShapeMap target =
        test_support::randomShape(rng, 10 + static_cast<int>(rng.uniformBelow(100)), 6, "random");
    space.emplace(WorkArea::around(target, {2, 2}), target.cells());
    const std::vector<Cell> rim = space->area().rimGroundCells();
    start = rim[rng.uniformBelow(rim.size())];
    std::vector<Cell> near;
    for (const Cell& c : space->freeCells()) {
      if (space->support(c) > (c.z == 0 ? 9 : 0) && c != start) near.push_back(c);
    }
    goal = near[rng.uniformBelow(near.size())];
    // Robots on random free cells (not the goal), the moving one on the start.
    const std::vector<Cell> free = space->freeCells();
    for (uint64_t n = rng.uniformBelow(40); n > 0; --n) {
      const Cell c = free[rng.uniformBelow(free.size())];
      if (c != goal && c != start && !space->hasRobot(c)) space->setRobot(c, true);
    }
    space->setRobot(start, true);
  }
  Rng rng;
  std::optional<ClimbableSpace> space;
  Cell start, goal;
};

void expectValidRoute(const ClimbableSpace& space, const MotionPlan& plan, Cell start, Cell goal,
                      const MotionPlannerConfig& config) {
  ASSERT_EQ(plan.status, MotionStatus::kExact);
  ASSERT_FALSE(plan.cells.empty());
  EXPECT_EQ(plan.cells.front(), start);
  EXPECT_EQ(plan.cells.back(), goal);
  EXPECT_TRUE(isFaceConnected(plan.cells));
  for (const Cell& c : plan.cells) {
    EXPECT_TRUE(space.isClimbable(c)) << toString(c);
    EXPECT_TRUE(space.isFree(c, start)) << toString(c);
  }
  EXPECT_EQ(plan.length, static_cast<double>(plan.cells.size() - 1));
  EXPECT_DOUBLE_EQ(plan.travelSeconds, travelSeconds(plan.cells, config));
}

TEST(MotionPlannerTest, RoutesOnRandomStructuresAgreeWithTheGridOracle) {
  // OMPL alone decides (no grid search first), so that the oracle checks OMPL.
  MotionPlannerConfig config;
  config.skipHopelessPlans = false;
  const MotionPlanner dut(config);
  int withRoute = 0, found = 0, withoutRoute = 0;
  for (uint64_t trial = 0; trial < 300; ++trial) {
    Trip trip(deriveSeed(2024, trial));
    const MotionPlan plan = dut.plan(*trip.space, trip.start, trip.goal, trip.rng);
    const bool exists = routeExists(*trip.space, trip.start, trip.goal);
    if (!exists) {
      ++withoutRoute;
      EXPECT_EQ(plan.status, MotionStatus::kNotFound) << "trial " << trial;
      EXPECT_TRUE(plan.cells.empty());
      continue;
    }
    ++withRoute;
    if (plan.status != MotionStatus::kExact) continue;
    ++found;
    expectValidRoute(*trip.space, plan, trip.start, trip.goal, config);
    EXPECT_GE(plan.cells.size(), shortestClimbableRoute(*trip.space, trip.start, trip.goal).size());
  }
  // Seed 2024, 300 trials: a route is found in at least 90 % of the trips that have one (the
  // measured rate is 100 %, see docs/motion.md); some trips have none (pockets, robots in the
  // way), and OMPL must return none for them.
  EXPECT_GE(found, 0.9 * withRoute) << found << " of " << withRoute;
  EXPECT_GT(withRoute, 200);
  EXPECT_GT(withoutRoute, 0);
  RecordProperty("found", found);
  RecordProperty("with_route", withRoute);
  RecordProperty("without_route", withoutRoute);
}

TEST(MotionPlannerTest, NeverRoutesThroughAWallOfRobots) {
  // A wall three high across the whole work area, its top row full of robots: the grid
  // search finds no way over, and neither does OMPL with every iteration it is given.
  ClimbableSpace space(WorkArea({-3, -3, 0}, {3, 3, 4}));
  for (int32_t y = -3; y <= 3; ++y) {
    for (int32_t z = 0; z <= 2; ++z) space.setCube({0, y, z});
    space.setRobot({0, y, 3}, true);
  }
  MotionPlannerConfig config;
  config.skipHopelessPlans = false;
  config.maxIterations = 3000;
  const MotionPlanner ompl(config);
  for (uint64_t seed = 1; seed <= 5; ++seed) {
    const MotionPlan plan = ompl.plan(space, {-2, 0, 0}, {2, 1, 0}, seed);
    EXPECT_EQ(plan.status, MotionStatus::kNotFound);
    EXPECT_GE(plan.iterations, config.maxIterations);
  }
  // With the grid search first, OMPL is not even run.
  const MotionPlanner dut;
  const MotionPlan plan = dut.plan(space, {-2, 0, 0}, {2, 1, 0}, 1);
  EXPECT_EQ(plan.status, MotionStatus::kNoRoute);
  EXPECT_EQ(plan.iterations, 0u);
  // One robot steps down: now there is a way over.
  space.setRobot({0, 2, 3}, false);
  const MotionPlan over = dut.plan(space, {-2, 0, 0}, {2, 1, 0}, 1);
  expectValidRoute(space, over, {-2, 0, 0}, {2, 1, 0}, dut.config());
  EXPECT_TRUE(std::count(over.cells.begin(), over.cells.end(), Cell{0, 2, 3}) == 1);
}

TEST(MotionPlannerTest, SameSeedSamePlanAlsoWithinOneProcess) {
  const MotionPlanner dut;
  Trip a(77), b(78);
  const MotionPlan first = dut.plan(*a.space, a.start, a.goal, 5);
  // Other plans in between draw from OMPL's global generator, if anything does.
  for (uint64_t seed = 0; seed < 3; ++seed) dut.plan(*b.space, b.start, b.goal, seed);
  const MotionPlan again = dut.plan(*a.space, a.start, a.goal, 5);
  const MotionPlan other = MotionPlanner().plan(*a.space, a.start, a.goal, 5);
  ASSERT_EQ(first.status, MotionStatus::kExact);
  EXPECT_EQ(again.cells, first.cells);
  EXPECT_EQ(again.iterations, first.iterations);
  EXPECT_EQ(again.pathStates, first.pathStates);
  EXPECT_EQ(other.cells, first.cells);
  EXPECT_EQ(other.iterations, first.iterations);
  // And the seed matters: other seeds explore differently.
  bool differs = false;
  for (uint64_t seed = 6; seed < 12 && !differs; ++seed) {
    differs = dut.plan(*a.space, a.start, a.goal, seed).iterations != first.iterations;
  }
  EXPECT_TRUE(differs);
}

TEST(MotionPlannerTest, OmplPrintsNothingOnStdout) {
  const MotionPlanner dut;
  Trip trip(3);
  testing::internal::CaptureStdout();
  dut.plan(*trip.space, trip.start, trip.goal, 1);
  EXPECT_EQ(testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(initOmplOnce(99), initOmplOnce(1));  // only the first call counts
}

TEST(MotionPlannerTest, StatusesForBadStartsAndGoals) {
  ClimbableSpace space(WorkArea({0, 0, 0}, {4, 4, 3}), std::vector<Cell>{{2, 2, 0}});
  space.setRobot({4, 4, 0}, true);
  const MotionPlanner dut;
  EXPECT_EQ(dut.plan(space, {2, 2, 0}, {0, 0, 0}, 1).status, MotionStatus::kInvalidStart);
  EXPECT_EQ(dut.plan(space, {0, 0, 2}, {0, 0, 0}, 1).status, MotionStatus::kInvalidStart);
  EXPECT_EQ(dut.plan(space, {0, 0, 0}, {4, 4, 0}, 1).status, MotionStatus::kInvalidGoal);
  EXPECT_EQ(dut.plan(space, {0, 0, 0}, {2, 2, 2}, 1).status, MotionStatus::kInvalidGoal);
  const MotionPlan stay = dut.plan(space, {0, 0, 0}, {0, 0, 0}, 1);
  EXPECT_EQ(stay.status, MotionStatus::kExact);
  EXPECT_EQ(stay.cells, (std::vector<Cell>{{0, 0, 0}}));
  EXPECT_EQ(stay.travelSeconds, 0.0);
  // The robot at the start is the one that moves.
  const MotionPlan away = dut.plan(space, {4, 4, 0}, {2, 2, 1}, 1);
  expectValidRoute(space, away, {4, 4, 0}, {2, 2, 1}, dut.config());
  EXPECT_EQ(toString(MotionStatus::kNoRoute), "no route");
}

TEST(MotionPlannerTest, ReplansWhenTheStructureChangesUnderARoute) {
  ClimbableSpace space(WorkArea({-3, -3, 0}, {3, 3, 3}));
  const MotionPlanner dut;
  const Cell start{-3, 0, 0}, goal{3, 0, 0};
  const MotionPlan before = dut.plan(space, start, goal, 1);
  expectValidRoute(space, before, start, goal, dut.config());
  EXPECT_EQ(before.cells.size(), std::size_t{7});  // straight along the ground
  // A cube is placed on the route: the robot notices and plans again.
  const uint64_t version = space.structureVersion();
  space.setCube({0, 0, 0});
  EXPECT_NE(space.structureVersion(), version);
  EXPECT_FALSE(routeStillFree(space, before.cells, 0, start));
  const MotionPlan after = dut.plan(space, start, goal, 2);
  expectValidRoute(space, after, start, goal, dut.config());
  EXPECT_EQ(std::count(after.cells.begin(), after.cells.end(), Cell{0, 0, 0}), 0);
}

TEST(MotionPlannerTest, TravelTimeUsesFlatUpAndDownSpeeds) {
  MotionPlannerConfig config;
  config.flatSpeed = 0.5;
  config.climbUpSpeed = 0.2;
  config.climbDownSpeed = 0.25;
  // Two flat steps (2 s each), two up (5 s each), three down (4 s each): 26 s.
  const std::vector<Cell> route = {{0, 0, 0}, {1, 0, 0}, {1, 0, 1}, {1, 0, 2},
                                   {2, 0, 2}, {2, 0, 1}, {2, 0, 0}, {2, 0, -1}};
  EXPECT_DOUBLE_EQ(travelSeconds(route, config), 26.0);
  EXPECT_EQ(travelSeconds(std::vector<Cell>{{0, 0, 0}}, config), 0.0);
  EXPECT_EQ(travelSeconds(std::vector<Cell>{}, config), 0.0);
  // A plan's time is its route's: over a one-cube bump, up one, across two, down one.
  ClimbableSpace space(WorkArea({0, 0, 0}, {2, 0, 2}), std::vector<Cell>{{1, 0, 0}});
  const MotionPlan plan = MotionPlanner(config).plan(space, {0, 0, 0}, {2, 0, 0}, 1);
  ASSERT_EQ(plan.status, MotionStatus::kExact);
  EXPECT_EQ(plan.cells, (std::vector<Cell>{{0, 0, 0}, {0, 0, 1}, {1, 0, 1}, {2, 0, 1}, {2, 0, 0}}));
  EXPECT_DOUBLE_EQ(plan.travelSeconds, 5 + 2 + 2 + 4);
}

TEST(MotionPlannerTest, RejectsBadConfigNamingTheFlag) {
  using Config = MotionPlannerConfig;
  EXPECT_EQ(support::validationError(Config{}), "no error");
  EXPECT_EQ(support::refusal<Config>("motion-iterations", 0),
            "--motion-iterations 0: expected at least 1");
  EXPECT_EQ(support::refusal<Config>("motion-range", 0),
            "--motion-range 0: expected a finite number > 0");
  EXPECT_EQ(support::refusal<Config>("flat-speed", -1),
            "--flat-speed -1: expected a finite number > 0");
  EXPECT_EQ(support::refusal<Config>("climb-up-speed", NAN),
            "--climb-up-speed nan: expected a finite number > 0");
  EXPECT_EQ(support::refusal<Config>("climb-down-speed", INFINITY),
            "--climb-down-speed inf: expected a finite number > 0");
  MotionPlannerConfig config;
  config.climbDownSpeed = INFINITY;
  EXPECT_THROW(MotionPlanner{config}, Error);
}

}  // namespace
}  // namespace swarmbuild
