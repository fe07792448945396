// The one file that includes OMPL. Everything OMPL sees of the world goes through
// isSegmentFree (climbable_space.hpp); everything the rest of swarmbuild sees of OMPL is a
// MotionPlan of cells.
#include "agents/motion_planner.hpp"

#include "agents/cell_traversal.hpp"
#include "maps/error.hpp"

#include <fmt/format.h>
#include <ompl/base/MotionValidator.h>
#include <ompl/base/PlannerStatus.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateSampler.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/base/terminationconditions/IterationTerminationCondition.h>
#include <ompl/datastructures/NearestNeighborsLinear.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/planners/rrt/RRTConnect.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <mutex>
#include <numbers>
#include <unordered_map>
#include <utility>

namespace swarmbuild {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;

Eigen::Vector3d pointOf(const ob::State* state) {
  const double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
  return {v[0], v[1], v[2]};
}

// Valid when every cell holding the point is free: the motion check of a zero-length motion, so
// that states and motions agree even for a point on a cell boundary.
class CellValidityChecker : public ob::StateValidityChecker {
 public:
  CellValidityChecker(ob::SpaceInformation* si, const ClimbableSpace& space, Cell self)
      : ob::StateValidityChecker(si), space_(space), self_(self) {}

  bool isValid(const ob::State* state) const override {
    const Eigen::Vector3d p = pointOf(state);
    return isSegmentFree(space_, p, p, self_);
  }

 private:
  const ClimbableSpace& space_;
  Cell self_;
};

// Exact: every cell the segment touches is checked (isSegmentFree), instead of OMPL's discrete
// checking at a resolution, which lets paths cut through forbidden cells.
class CellMotionValidator : public ob::MotionValidator {
 public:
  CellMotionValidator(ob::SpaceInformation* si, const ClimbableSpace& space, Cell self)
      : ob::MotionValidator(si), space_(space), self_(self) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const bool clear = isSegmentFree(space_, pointOf(s1), pointOf(s2), self_);
    ++(clear ? valid_ : invalid_);
    return clear;
  }

  // lastValid.second: a fraction just before the segment first touches a blocked cell.
  bool checkMotion(const ob::State* s1, const ob::State* s2,
                   std::pair<ob::State*, double>& lastValid) const override {
    const Eigen::Vector3d a = pointOf(s1), b = pointOf(s2);
    double firstBlocked = 2.0;
    if (!isSegmentFree(space_, a, a, self_)) {
      firstBlocked = 0.0;
    } else if (!isSegmentFree(space_, a, b, self_)) {
      if (a.allFinite() && b.allFinite()) {
        forEachCellTouched(a, b, [&](Cell c, double t) {
          if (!space_.isFree(c, self_)) firstBlocked = std::min(firstBlocked, t);
          return true;
        });
      }
      firstBlocked = std::min(firstBlocked, 1.0);
    }
    if (firstBlocked > 1.0) {
      ++valid_;
      return true;
    }
    lastValid.second = std::max(0.0, firstBlocked - 1e-6);
    if (lastValid.first != nullptr) {
      si_->getStateSpace()->interpolate(s1, s2, lastValid.second, lastValid.first);
    }
    ++invalid_;
    return false;
  }

 private:
  const ClimbableSpace& space_;
  Cell self_;
};

// Uniform over the free volume: a free cell drawn uniformly, then a point uniform in its cube.
// Draws from our own generator, seeded per plan (OMPL's StateSampler::rng_ is never used), so
// that plans repeat within a process as well as across processes.
class FreeCellSampler : public ob::StateSampler {
 public:
  FreeCellSampler(const ob::StateSpace* space, std::shared_ptr<const std::vector<Cell>> cells,
                  uint64_t seed)
      : ob::StateSampler(space), cells_(std::move(cells)), draws_(seed) {}

  void sampleUniform(ob::State* state) override {
    const Cell c = (*cells_)[draws_.uniformBelow(cells_->size())];
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    v[0] = c.x - 0.5 + draws_.uniform01();
    v[1] = c.y - 0.5 + draws_.uniform01();
    v[2] = c.z - 0.5 + draws_.uniform01();
  }

  void sampleUniformNear(ob::State* state, const ob::State* near, double distance) override {
    const double* m = near->as<ob::RealVectorStateSpace::StateType>()->values;
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int i = 0; i < 3; ++i) v[i] = m[i] + distance * (2 * draws_.uniform01() - 1);
    space_->enforceBounds(state);
  }

  void sampleGaussian(ob::State* state, const ob::State* mean, double stdDev) override {
    const double* m = mean->as<ob::RealVectorStateSpace::StateType>()->values;
    double* v = state->as<ob::RealVectorStateSpace::StateType>()->values;
    for (int i = 0; i < 3; ++i) {
      // Box-Muller, one normal per pair of uniforms.
      const double r = std::sqrt(-2 * std::log1p(-draws_.uniform01()));
      v[i] = m[i] + stdDev * r * std::cos(2 * std::numbers::pi * draws_.uniform01());
    }
    space_->enforceBounds(state);
  }

 private:
  std::shared_ptr<const std::vector<Cell>> cells_;
  Rng draws_;
};

// A shortest face-connected route from `start` to `goal` through free cells that the polyline
// `points` touches; empty if there is none. Breadth-first search over the touched cells, kept
// sorted: deterministic.
std::vector<Cell> routeThrough(const ClimbableSpace& space, Cell self,
                               std::span<const Eigen::Vector3d> points, Cell start, Cell goal) {
  std::vector<Cell> cells;
  for (std::size_t i = 0; i + 1 < points.size(); ++i) {
    forEachCellTouched(points[i], points[i + 1], [&](Cell c, double) {
      if (space.isFree(c, self)) cells.push_back(c);
      return true;
    });
  }
  std::sort(cells.begin(), cells.end());
  cells.erase(std::unique(cells.begin(), cells.end()), cells.end());
  const auto find = [&](Cell c) -> int64_t {
    const auto it = std::lower_bound(cells.begin(), cells.end(), c);
    return it != cells.end() && *it == c ? it - cells.begin() : -1;
  };
  const int64_t from = find(start), to = find(goal);
  if (from < 0 || to < 0) return {};
  std::vector<int64_t> parent(cells.size(), -1);
  std::vector<int64_t> queue{from};
  parent[static_cast<std::size_t>(from)] = from;
  for (std::size_t head = 0; head < queue.size() && parent[static_cast<std::size_t>(to)] < 0;
       ++head) {
    const int64_t c = queue[head];
    for (const Cell& d : kFaceOffsets) {
      const int64_t n = find(cells[static_cast<std::size_t>(c)] + d);
      if (n < 0 || parent[static_cast<std::size_t>(n)] >= 0) continue;
      parent[static_cast<std::size_t>(n)] = c;
      queue.push_back(n);
    }
  }
  if (parent[static_cast<std::size_t>(to)] < 0) return {};
  std::vector<Cell> route;
  for (int64_t c = to; c != from; c = parent[static_cast<std::size_t>(c)]) {
    route.push_back(cells[static_cast<std::size_t>(c)]);
  }
  route.push_back(start);
  std::reverse(route.begin(), route.end());
  return route;
}

// Cuts out every cycle (a cell visited twice): the route stays face-connected.
void removeLoops(std::vector<Cell>& route) {
  std::vector<Cell> out;
  std::unordered_map<Cell, std::size_t, CellHash> position;
  for (const Cell& c : route) {
    const auto it = position.find(c);
    if (it != position.end()) {
      for (std::size_t k = it->second + 1; k < out.size(); ++k) position.erase(out[k]);
      out.resize(it->second + 1);
      continue;
    }
    position.emplace(c, out.size());
    out.push_back(c);
  }
  route = std::move(out);
}

// Greedy and deterministic: from each cell, jump to the farthest later cell that a free
// straight segment reaches in fewer face steps than the route takes.
void shortcut(const ClimbableSpace& space, Cell self, std::vector<Cell>& route) {
  std::vector<Cell> out{route.front()};
  std::size_t i = 0;
  while (i + 1 < route.size()) {
    std::size_t next = i + 1;
    std::vector<Cell> piece;
    for (std::size_t j = route.size() - 1; j > i + 1; --j) {
      if (static_cast<std::size_t>(manhattan(route[i], route[j])) >= j - i) continue;
      const Eigen::Vector3d ends[2] = {centre(route[i]), centre(route[j])};
      if (!isSegmentFree(space, ends[0], ends[1], self)) continue;
      piece = routeThrough(space, self, ends, route[i], route[j]);
      if (!piece.empty()) {
        next = j;
        break;
      }
    }
    if (piece.empty()) {
      out.push_back(route[next]);
    } else {
      out.insert(out.end(), piece.begin() + 1, piece.end());
    }
    i = next;
  }
  removeLoops(out);
  route = std::move(out);
}

void finish(MotionPlan& plan, const MotionPlannerConfig& config) {
  plan.length = plan.cells.empty() ? 0.0 : static_cast<double>(plan.cells.size() - 1);
  plan.travelSeconds = travelSeconds(plan.cells, config);
}

}  // namespace

std::string_view toString(MotionStatus status) {
  switch (status) {
    case MotionStatus::kExact:
      return "exact";
    case MotionStatus::kNoRoute:
      return "no route";
    case MotionStatus::kNotFound:
      return "not found";
    case MotionStatus::kInvalidStart:
      return "invalid start";
    case MotionStatus::kInvalidGoal:
      return "invalid goal";
  }
  return "unknown";
}

double stepSeconds(Cell from, Cell to, const MotionPlannerConfig& config) {
  const int32_t dz = to.z - from.z;
  return 1.0 / (dz > 0 ? config.climbUpSpeed : dz < 0 ? config.climbDownSpeed : config.flatSpeed);
}

double travelSeconds(std::span<const Cell> route, const MotionPlannerConfig& config) {
  double seconds = 0;
  for (std::size_t i = 1; i < route.size(); ++i)
    seconds += stepSeconds(route[i - 1], route[i], config);
  return seconds;
}

uint32_t initOmplOnce(uint64_t seed) {
  static std::once_flag once;
  static uint32_t omplSeed = 0;
  std::call_once(once, [seed] {
    // Info and debug messages go to stdout with OMPL's default handler; warnings and errors to
    // stderr.
    ompl::msg::setLogLevel(ompl::msg::LOG_WARN);
    // OMPL refuses 0.
    omplSeed = static_cast<uint32_t>(deriveSeed(seed, "ompl") % 0xFFFFFFFFULL) + 1;
    ompl::RNG::setSeed(omplSeed);
  });
  return omplSeed;
}

MotionPlanner::MotionPlanner(const MotionPlannerConfig& config) : config_(config) {
  config_.validate();
  initOmplOnce(1);
}

MotionPlan MotionPlanner::plan(const ClimbableSpace& space, Cell start, Cell goal,
                               uint64_t seed) const {
  MotionPlan plan;
  if (!space.isFree(start, start)) {
    plan.status = MotionStatus::kInvalidStart;
    return plan;
  }
  if (!space.isFree(goal, start)) {
    plan.status = MotionStatus::kInvalidGoal;
    return plan;
  }
  if (start == goal) {
    plan.status = MotionStatus::kExact;
    plan.cells = {start};
    return plan;
  }
  if (config_.skipHopelessPlans && !routeExists(space, start, goal)) {
    plan.status = MotionStatus::kNoRoute;
    return plan;
  }

  auto stateSpace = std::make_shared<ob::RealVectorStateSpace>(3);
  ob::RealVectorBounds bounds(3);
  const Cell lo = space.area().min(), hi = space.area().max();
  bounds.setLow(0, lo.x - 0.5);
  bounds.setLow(1, lo.y - 0.5);
  bounds.setLow(2, lo.z - 0.5);
  bounds.setHigh(0, hi.x + 0.5);
  bounds.setHigh(1, hi.y + 0.5);
  bounds.setHigh(2, hi.z + 0.5);
  stateSpace->setBounds(bounds);
  auto freeCells = std::make_shared<const std::vector<Cell>>(space.freeCells(start));
  const uint64_t samplerSeed = deriveSeed(seed, "motion-sampler");
  auto allocations = std::make_shared<uint64_t>(0);
  stateSpace->setStateSamplerAllocator(
      [freeCells, samplerSeed, allocations](const ob::StateSpace* s) -> ob::StateSamplerPtr {
        return std::make_shared<FreeCellSampler>(s, freeCells,
                                                 deriveSeed(samplerSeed, (*allocations)++));
      });

  auto si = std::make_shared<ob::SpaceInformation>(stateSpace);
  si->setStateValidityChecker(std::make_shared<CellValidityChecker>(si.get(), space, start));
  si->setMotionValidator(std::make_shared<CellMotionValidator>(si.get(), space, start));
  si->setup();

  ob::ScopedState<ob::RealVectorStateSpace> from(stateSpace), to(stateSpace);
  from[0] = start.x;
  from[1] = start.y;
  from[2] = start.z;
  to[0] = goal.x;
  to[1] = goal.y;
  to[2] = goal.z;
  auto problem = std::make_shared<ob::ProblemDefinition>(si);
  problem->setStartAndGoalStates(from, to);

  og::RRTConnect rrt(si);
  rrt.setRange(config_.range);
  rrt.setProblemDefinition(problem);
  // Linear search: OMPL's default (GNAT) picks pivots with OMPL's global generator.
  rrt.setNearestNeighbors<ompl::NearestNeighborsLinear>();
  ob::IterationTerminationCondition iterations(config_.maxIterations);
  const ob::PlannerStatus status = rrt.solve(iterations);
  plan.iterations = iterations.getTimesCalled();
  if (status != ob::PlannerStatus::EXACT_SOLUTION || !problem->hasExactSolution()) {
    plan.status = MotionStatus::kNotFound;
    return plan;
  }

  const auto& path = static_cast<const og::PathGeometric&>(*problem->getSolutionPath());
  std::vector<Eigen::Vector3d> points;
  for (unsigned k = 0; k < path.getStateCount(); ++k) points.push_back(pointOf(path.getState(k)));
  plan.pathStates = points.size();
  plan.cells = routeThrough(space, start, points, start, goal);
  SWARMBUILD_DEMAND(!plan.cells.empty(), "an exact OMPL path without a route through its cells");
  if (config_.shortcut) shortcut(space, start, plan.cells);
  SWARMBUILD_DEMAND(plan.cells.front() == start && plan.cells.back() == goal &&
                        isFaceConnected(plan.cells) &&
                        std::all_of(plan.cells.begin(), plan.cells.end(),
                                    [&](Cell c) { return space.isFree(c, start); }),
                    "a motion plan route that is not a free face-connected route");
  plan.status = MotionStatus::kExact;
  finish(plan, config_);
  return plan;
}

}  // namespace swarmbuild
