// The work area and the climbable space on hand-made cases (the 26-neighbour rule, edge and
// corner contact, the work area's bounds, robots blocking cells), the incremental neighbour
// counts against a brute-force count, and the grid route search.
#include "agents/climbable_space.hpp"

#include "agents/work_area.hpp"
#include "maps/error.hpp"
#include "planner/random.hpp"

#include <gtest/gtest.h>

#include <optional>
#include <set>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

// A work area over [-3, 3] x [-3, 3] x [0, 4].
const WorkArea kArea({-3, -3, 0}, {3, 3, 4});

std::string errorText(auto&& action) {
  try {
    action();
  } catch (const Error& e) {
    return e.what();
  }
  return "no error";
}

TEST(WorkAreaTest, IsTheFootprintPlusMarginAndTheHeightPlusHeadroom) {
  const ShapeMap target({{0, 0, 0}, {0, 0, 1}, {1, 0, 0}}, "ell");
  const WorkArea dut = WorkArea::around(target);
  EXPECT_EQ(dut.min(), (Cell{-3, -3, 0}));
  EXPECT_EQ(dut.max(), (Cell{4, 3, 3}));
  EXPECT_EQ(dut.cellCount(), 8 * 7 * 4);
  EXPECT_TRUE(dut.contains({4, 3, 3}));
  EXPECT_FALSE(dut.contains({5, 0, 0}));
  EXPECT_FALSE(dut.contains({0, 0, -1}));
  EXPECT_FALSE(dut.contains({0, 0, 4}));
  const std::vector<Cell> rim = dut.rimGroundCells();
  EXPECT_EQ(rim.size(), std::size_t{8 * 7 - 6 * 5});
  for (const Cell& c : rim) {
    EXPECT_EQ(c.z, 0);
    EXPECT_TRUE(c.x == -3 || c.x == 4 || c.y == -3 || c.y == 3) << toString(c);
  }
  const WorkArea tight = WorkArea::around(target, {0, 1});
  EXPECT_EQ(tight.min(), (Cell{0, 0, 0}));
  EXPECT_EQ(tight.max(), (Cell{1, 0, 2}));
}

TEST(WorkAreaTest, RejectsBadInputWithItsValue) {
  EXPECT_EQ(errorText([] {
              WorkAreaConfig{-1, 2}.validate();
            }),
            "WorkAreaConfig.margin -1: expected 0 to 1024 cells");
  EXPECT_EQ(errorText([] {
              WorkAreaConfig{3, 0}.validate();
            }),
            "WorkAreaConfig.headroom 0: expected 1 to 1024 cells");
  EXPECT_EQ(errorText([] {
              WorkArea({0, 0, 1}, {2, 2, 2});
            }),
            "work area (0,0,1)..(2,2,2): the lowest layer must be z = 0");
  EXPECT_EQ(errorText([] {
              WorkArea({0, 0, 0}, {-1, 2, 2});
            }),
            "work area (0,0,0)..(-1,2,2): expected min <= max and extents below 65536 cells");
  EXPECT_EQ(errorText([] { WorkArea::around(ShapeMap({}, "nothing")); }),
            "nothing: no work area around an empty target");
}

TEST(ClimbableSpaceTest, GroundLayerIsClimbableAndNothingAboveIt) {
  const ClimbableSpace dut(kArea);
  for (int32_t x = -3; x <= 3; ++x) {
    for (int32_t y = -3; y <= 3; ++y) {
      EXPECT_TRUE(dut.isClimbable({x, y, 0}));
      EXPECT_EQ(dut.support({x, y, 0}), 9);
      EXPECT_FALSE(dut.isClimbable({x, y, 1}));
      EXPECT_FALSE(dut.isClimbable({x, y, -1}));  // the ground itself
    }
  }
  // Outside the work area, even on the ground.
  EXPECT_FALSE(dut.isClimbable({4, 0, 0}));
  EXPECT_FALSE(dut.isClimbable({0, -4, 0}));
  EXPECT_FALSE(dut.isClimbable({100, 100, 100}));
}

TEST(ClimbableSpaceTest, TwentySixNeighbourRuleWithEdgeAndCornerContact) {
  // A column of three cubes at the origin.
  const std::vector<Cell> column = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}};
  ClimbableSpace dut(kArea, column);
  for (const Cell& c : column) {
    EXPECT_FALSE(dut.isClimbable(c));
    EXPECT_TRUE(dut.hasCube(c));
  }
  EXPECT_TRUE(dut.isClimbable({0, 0, 3}));   // face contact, on top
  EXPECT_TRUE(dut.isClimbable({1, 0, 3}));   // edge contact only
  EXPECT_TRUE(dut.isClimbable({1, 1, 3}));   // corner contact only
  EXPECT_TRUE(dut.isClimbable({-1, 1, 2}));  // edge contact (vertical edge) and more
  EXPECT_EQ(dut.support({1, 1, 3}), 1);
  EXPECT_EQ(dut.support({1, 0, 3}), 1);
  EXPECT_EQ(dut.support({0, 0, 3}), 1);
  EXPECT_EQ(dut.support({1, 0, 1}), 3);      // beside the middle cube: three in its column
  EXPECT_FALSE(dut.isClimbable({2, 0, 1}));  // two cells away
  EXPECT_FALSE(dut.isClimbable({0, 0, 4}));
  EXPECT_FALSE(dut.isClimbable({2, 2, 3}));
  // Taking the top cube away: its neighbours above lose their only support.
  dut.setCube({0, 0, 2}, false);
  EXPECT_FALSE(dut.isClimbable({1, 1, 3}));
  EXPECT_FALSE(dut.isClimbable({0, 0, 3}));
  EXPECT_TRUE(dut.isClimbable({0, 0, 2}));
  EXPECT_TRUE(dut.isClimbable({1, 1, 2}));
}

TEST(ClimbableSpaceTest, WorkAreaBoundsCutClimbableCells) {
  // A cube in the top corner of the work area: its neighbours beyond the area are not
  // climbable, those inside are.
  ClimbableSpace dut(kArea, std::vector<Cell>{{3, 3, 4}});
  EXPECT_TRUE(dut.isClimbable({2, 2, 4}));
  EXPECT_TRUE(dut.isClimbable({2, 3, 3}));
  EXPECT_FALSE(dut.isClimbable({3, 3, 5}));
  EXPECT_FALSE(dut.isClimbable({4, 3, 4}));
  EXPECT_FALSE(dut.isClimbable({3, 4, 3}));
  EXPECT_EQ(dut.support({3, 3, 5}), 1);  // counted in the grid's border, never climbable
  EXPECT_EQ(dut.support({3, 3, 7}), 0);  // beyond the grid: nothing counted
}

TEST(ClimbableSpaceTest, RobotsBlockCellsButNotTheirOwn) {
  ClimbableSpace dut(kArea);
  dut.setRobot({1, 1, 0}, true);
  EXPECT_EQ(dut.robotCount(), 1);
  EXPECT_TRUE(dut.hasRobot({1, 1, 0}));
  EXPECT_TRUE(dut.isClimbable({1, 1, 0}));
  EXPECT_FALSE(dut.isFree({1, 1, 0}));
  EXPECT_TRUE(dut.isFree({1, 1, 0}, Cell{1, 1, 0}));   // the robot itself
  EXPECT_FALSE(dut.isFree({1, 1, 0}, Cell{0, 0, 0}));  // someone else
  EXPECT_TRUE(dut.isFree({0, 0, 0}));
  const std::vector<Cell> free = dut.freeCells();
  EXPECT_EQ(free.size(), std::size_t{48});
  EXPECT_EQ(dut.freeCells(Cell{1, 1, 0}).size(), std::size_t{49});
  dut.setRobot({1, 1, 0}, false);
  EXPECT_TRUE(dut.isFree({1, 1, 0}));
  EXPECT_EQ(dut.robotCount(), 0);
}

// freeCells keeps the climbable cells between cube changes: after random cubes and robots come
// and go, it is still every cell isFree says, in canonical (x, then y, then z) order.
TEST(ClimbableSpaceTest, FreeCellsFollowCubesAndRobots) {
  ClimbableSpace dut(kArea);
  Rng rng(7);
  std::set<Cell> robots;
  for (int step = 0; step < 400; ++step) {
    const Cell c{static_cast<int32_t>(rng.uniformBelow(7)) - 3,
                 static_cast<int32_t>(rng.uniformBelow(7)) - 3,
                 static_cast<int32_t>(rng.uniformBelow(3))};
    if (robots.count(c) > 0) {
      dut.setRobot(c, false);
      robots.erase(c);
    } else if (step % 3 == 0) {
      dut.setCube(c, !dut.hasCube(c));
    } else if (!dut.hasCube(c)) {
      dut.setRobot(c, true);
      robots.insert(c);
    }
    const std::optional<Cell> self =
        robots.empty() ? std::nullopt : std::optional<Cell>(*robots.begin());
    std::vector<Cell> expected;
    for (int32_t x = -3; x <= 3; ++x)
      for (int32_t y = -3; y <= 3; ++y)
        for (int32_t z = 0; z <= 4; ++z)
          if (dut.isFree({x, y, z}, self)) expected.push_back({x, y, z});
    ASSERT_EQ(dut.freeCells(self), expected) << "step " << step;
  }
}

TEST(ClimbableSpaceDeathTest, TwoRobotsNeverShareACell) {
  ClimbableSpace dut(kArea);
  dut.setRobot({0, 0, 0}, true);
  EXPECT_DEATH(dut.setRobot({0, 0, 0}, true), "two robots in cell \\(0,0,0\\)");
  EXPECT_DEATH(dut.setCube({0, 0, 0}), "cube \\(0,0,0\\) on a robot");
  EXPECT_DEATH(dut.setRobot({9, 0, 0}, true), "outside the work area");
}

TEST(ClimbableSpaceTest, IncrementalCountsMatchABruteForceCount) {
  Rng rng(11);
  ClimbableSpace dut(kArea);
  std::set<Cell> cubes;
  const auto bruteSupport = [&](Cell c) {
    int n = 0;
    for (int dz = -1; dz <= 1; ++dz) {
      for (int dy = -1; dy <= 1; ++dy) {
        for (int dx = -1; dx <= 1; ++dx) {
          const Cell m = c + Cell{dx, dy, dz};
          if ((dx != 0 || dy != 0 || dz != 0) && (m.z == -1 || cubes.contains(m))) ++n;
        }
      }
    }
    return n;
  };
  uint64_t version = dut.structureVersion();
  for (int step = 0; step < 400; ++step) {
    const Cell c{static_cast<int32_t>(rng.uniformBelow(7)) - 3,
                 static_cast<int32_t>(rng.uniformBelow(7)) - 3,
                 static_cast<int32_t>(rng.uniformBelow(5))};
    const bool present = rng.uniformBelow(3) != 0;
    const bool changes = cubes.contains(c) != present;
    dut.setCube(c, present);
    if (present) {
      cubes.insert(c);
    } else {
      cubes.erase(c);
    }
    EXPECT_EQ(dut.structureVersion(), version + (changes ? 1 : 0));
    version = dut.structureVersion();
    if (step % 40 != 39) continue;
    for (int32_t x = -3; x <= 3; ++x) {
      for (int32_t y = -3; y <= 3; ++y) {
        for (int32_t z = 0; z <= 4; ++z) {
          const Cell cell{x, y, z};
          ASSERT_EQ(dut.support(cell), bruteSupport(cell)) << toString(cell);
          ASSERT_EQ(dut.isClimbable(cell), !cubes.contains(cell) && bruteSupport(cell) > 0);
        }
      }
    }
  }
}

TEST(ClimbableRouteTest, ShortestRouteOnTheGroundAndOverAWall) {
  ClimbableSpace dut(kArea);
  const std::vector<Cell> flat = shortestClimbableRoute(dut, {-3, -3, 0}, {3, 3, 0});
  ASSERT_EQ(flat.size(), std::size_t{13});
  EXPECT_TRUE(isFaceConnected(flat));
  EXPECT_EQ(flat.front(), (Cell{-3, -3, 0}));
  EXPECT_EQ(flat.back(), (Cell{3, 3, 0}));
  // A wall x == 0, two high, across the whole area: the way over it climbs to z = 2 and down.
  for (int32_t y = -3; y <= 3; ++y) {
    dut.setCube({0, y, 0});
    dut.setCube({0, y, 1});
  }
  const std::vector<Cell> over = shortestClimbableRoute(dut, {-1, 0, 0}, {1, 0, 0});
  EXPECT_EQ(over,
            (std::vector<Cell>{
                {-1, 0, 0}, {-1, 0, 1}, {-1, 0, 2}, {0, 0, 2}, {1, 0, 2}, {1, 0, 1}, {1, 0, 0}}));
  EXPECT_TRUE(routeExists(dut, {-1, 0, 0}, {1, 0, 0}));
  EXPECT_TRUE(routeStillFree(dut, over, 0, over.front()));
  // A robot on top of the wall at y == 0 does not block: the way goes around it along the top.
  dut.setRobot({0, 0, 2}, true);
  EXPECT_FALSE(routeStillFree(dut, over, 0, over.front()));
  EXPECT_TRUE(routeStillFree(dut, over, 4, over[4]));  // the part already past it
  const std::vector<Cell> around = shortestClimbableRoute(dut, {-1, 0, 0}, {1, 0, 0});
  EXPECT_EQ(around.size(), std::size_t{9});
  // The wall three high and the top row full of robots: no way over.
  dut.setRobot({0, 0, 2}, false);
  for (int32_t y = -3; y <= 3; ++y) dut.setCube({0, y, 2});
  for (int32_t y = -3; y <= 3; ++y) dut.setRobot({0, y, 3}, true);
  EXPECT_FALSE(routeExists(dut, {-1, 0, 0}, {1, 0, 0}));
  EXPECT_TRUE(shortestClimbableRoute(dut, {-1, 0, 0}, {1, 0, 0}).empty());
  // Start or goal not free: no route; start == goal: the one cell.
  EXPECT_TRUE(shortestClimbableRoute(dut, {0, 0, 0}, {1, 0, 0}).empty());
  EXPECT_TRUE(shortestClimbableRoute(dut, {-1, 0, 0}, {0, 0, 3}).empty());
  EXPECT_EQ(shortestClimbableRoute(dut, {-1, 0, 0}, {-1, 0, 0}).size(), std::size_t{1});
}

TEST(ClimbableRouteTest, MovingRobotDoesNotBlockItself) {
  ClimbableSpace dut(kArea);
  dut.setRobot({0, 0, 0}, true);
  EXPECT_TRUE(routeExists(dut, {0, 0, 0}, {2, 0, 0}));
  EXPECT_FALSE(routeExists(dut, {1, 0, 0}, {0, 0, 0}));  // a robot on the goal
}

TEST(ClimbableRouteTest, StructureChangeUnderARouteIsNoticed) {
  ClimbableSpace dut(kArea);
  const std::vector<Cell> route = shortestClimbableRoute(dut, {-3, 0, 0}, {3, 0, 0});
  const uint64_t version = dut.structureVersion();
  dut.setCube(route[3]);
  EXPECT_NE(dut.structureVersion(), version);
  EXPECT_FALSE(routeStillFree(dut, route, 0, route[0]));
  EXPECT_TRUE(routeStillFree(dut, route, 4, route[4]));
  EXPECT_FALSE(routeStillFree(dut, std::vector<Cell>{{0, 0, 0}, {2, 0, 0}}, 0, {0, 0, 0}));
}

}  // namespace
}  // namespace swarmbuild
