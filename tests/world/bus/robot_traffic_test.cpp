// RobotTraffic's check that robots on the lattice never share a cell: hand-made traffic, each
// test one way two robots can (or cannot) meet.
#include "world/bus/robot_traffic.hpp"

#include <fmt/format.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

namespace swarmbuild {
namespace {

constexpr SimTime kSecond = kMicrosPerSecond;

RobotState standing(const std::string& robot, SimTime t, Cell where,
                    RobotMode mode = RobotMode::kCarrying) {
  return RobotState{t, robot, mode, where, true, Cell{}, -1, 0};
}

/// A route planned at `t` from cells[0], one step a second, the first at once.
RobotRoute route(const std::string& robot, SimTime t, std::vector<Cell> cells) {
  std::vector<SimTime> enterAt(cells.size(), t);
  for (std::size_t k = 2; k < cells.size(); ++k) enterAt[k] = enterAt[k - 1] + kSecond;
  return RobotRoute{t,    robot,  RobotRoute::Kind::kRoute, RobotRoute::Reason::kToSite,
                    true, Cell{}, std::move(cells),         std::move(enterAt)};
}

RobotRoute end(const std::string& robot, SimTime t, Cell where) {
  return RobotRoute{
      t, robot, RobotRoute::Kind::kEnd, RobotRoute::Reason::kBlocked, true, Cell{}, {where}, {t}};
}

std::string problems(const RobotTraffic& traffic) {
  std::string out;
  for (const std::string& p : traffic.problems()) out += p + "\n";
  return out;
}

TEST(RobotTrafficTest, TwoRobotsInOneCellAreCaughtWhenTheRouteEntersIt) {
  RobotTraffic traffic;
  traffic.take(standing("robot-1", 0, {2, 0, 0}));
  traffic.take(standing("robot-2", 0, {0, 0, 0}));
  // robot-2 walks (0,0,0) -> (1,0,0) at 0 s -> (2,0,0) at 1 s, where robot-1 stands.
  traffic.take(route("robot-2", 0, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}}));
  traffic.finish(10 * kSecond);
  ASSERT_EQ(traffic.problems().size(), 1u) << problems(traffic);
  EXPECT_EQ(traffic.problems().front(), "robot-1 and robot-2 both in (2,0,0) at 1.000000 s");
}

TEST(RobotTrafficTest, AStepPredictedAfterTheLastMessageIsCheckedOnlyByFinish) {
  RobotTraffic traffic;
  traffic.take(standing("robot-1", 0, {2, 0, 0}));
  traffic.take(route("robot-2", 0, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}));
  EXPECT_TRUE(traffic.problems().empty()) << problems(traffic);
  // The log ends before the step at 1 s: it never happened.
  traffic.finish(kSecond / 2);
  EXPECT_TRUE(traffic.problems().empty()) << problems(traffic);
  traffic.finish(kSecond);
  EXPECT_EQ(traffic.problems().size(), 1u) << problems(traffic);
}

TEST(RobotTrafficTest, ARouteCutShortBeforeTheCellNeverEntersIt) {
  RobotTraffic traffic;
  traffic.take(standing("robot-1", 0, {2, 0, 0}));
  traffic.take(route("robot-2", 0, {{0, 0, 0}, {1, 0, 0}, {2, 0, 0}}));
  // Blocked at the moment of the step: it stays in (1,0,0).
  traffic.take(end("robot-2", kSecond, {1, 0, 0}));
  traffic.finish(10 * kSecond);
  EXPECT_TRUE(traffic.problems().empty()) << problems(traffic);
  EXPECT_EQ(traffic.position("robot-2", 5 * kSecond), (Cell{1, 0, 0}));
}

TEST(RobotTrafficTest, OneMayEnterTheCellAnotherLeavesAtTheSameMoment) {
  RobotTraffic traffic;
  // robot-1 leaves (1,0,0) for (1,1,0) at 1 s; robot-2 enters (1,0,0) at 1 s.
  traffic.take(standing("robot-1", 0, {1, 0, 0}));
  traffic.take(standing("robot-2", 0, {-1, 0, 0}));
  traffic.take(route("robot-2", 0, {{-1, 0, 0}, {0, 0, 0}, {1, 0, 0}}));
  traffic.take(route("robot-1", kSecond, {{1, 0, 0}, {1, 1, 0}}));
  traffic.finish(10 * kSecond);
  EXPECT_TRUE(traffic.problems().empty()) << problems(traffic);
  EXPECT_EQ(traffic.position("robot-2", 2 * kSecond), (Cell{1, 0, 0}));
}

TEST(RobotTrafficTest, RobotsThatTradeCellsAtOneMomentAreCaught) {
  RobotTraffic traffic;
  traffic.take(standing("robot-1", 0, {0, 0, 0}));
  traffic.take(standing("robot-2", 0, {1, 0, 0}));
  traffic.take(route("robot-1", kSecond, {{0, 0, 0}, {1, 0, 0}}));
  traffic.take(route("robot-2", kSecond, {{1, 0, 0}, {0, 0, 0}}));
  traffic.finish(10 * kSecond);
  ASSERT_EQ(traffic.problems().size(), 1u) << problems(traffic);
  EXPECT_EQ(traffic.problems().front(),
            "2 robots trade cells at 1.000000 s: robot-1 (0,0,0) to (1,0,0), "
            "robot-2 (1,0,0) to (0,0,0)");
}

TEST(RobotTrafficTest, AChainOfRobotsEachIntoTheCellTheOneAheadLeftIsFine) {
  RobotTraffic traffic;
  for (int k = 0; k < 3; ++k) traffic.take(standing(fmt::format("robot-{}", k), 0, {k, 0, 0}));
  for (int k = 0; k < 3; ++k) {
    traffic.take(route(fmt::format("robot-{}", k), kSecond, {{k, 0, 0}, {k + 1, 0, 0}}));
  }
  traffic.finish(10 * kSecond);
  EXPECT_TRUE(traffic.problems().empty()) << problems(traffic);
}

TEST(RobotTrafficTest, RobotsInADepotShareItsCellAndTheOneLeavingHoldsTheDoor) {
  RobotTraffic traffic;
  const Cell door{-5, -5, 0};
  traffic.take(standing("robot-1", 0, door, RobotMode::kPickingUp));
  traffic.take(standing("robot-2", 0, door, RobotMode::kPickingUp));
  traffic.take(standing("robot-1", kSecond, door));  // out of the depot onto its door
  traffic.take(route("robot-1", kSecond, {door, {-4, -5, 0}}));
  EXPECT_TRUE(traffic.problems().empty()) << problems(traffic);
  // robot-2 comes out while robot-1 is still on the door (it left it at 1 s: fine at 2 s), and
  // robot-1 comes back the moment after robot-2 took the door.
  traffic.take(standing("robot-2", 2 * kSecond, door));
  traffic.take(route("robot-1", 3 * kSecond, {{-4, -5, 0}, door}));
  traffic.finish(10 * kSecond);
  ASSERT_EQ(traffic.problems().size(), 1u) << problems(traffic);
  EXPECT_EQ(traffic.problems().front(), "robot-2 and robot-1 both in (-5,-5,0) at 3.000000 s");
}

TEST(RobotTrafficTest, ARobotBackInADepotLeavesItsCellFree) {
  RobotTraffic traffic;
  const Cell door{-5, -5, 0};
  traffic.take(standing("robot-1", 0, door));
  traffic.take(standing("robot-1", kSecond, door, RobotMode::kPickingUp));
  traffic.take(standing("robot-2", 2 * kSecond, door));
  // Out again, onto the door robot-2 holds: both there.
  traffic.take(standing("robot-1", 3 * kSecond, door));
  traffic.finish(10 * kSecond);
  ASSERT_EQ(traffic.problems().size(), 1u) << problems(traffic);
  EXPECT_EQ(traffic.problems().front(), "robot-2 and robot-1 both in (-5,-5,0) at 3.000000 s");
}

}  // namespace
}  // namespace swarmbuild
