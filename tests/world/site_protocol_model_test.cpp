// Model checking of the asynchronous site protocol (DESIGN.md section 3) on small shapes:
// every interleaving the protocol allows is enumerated — any outstanding site deposited in
// any order while it is legal, reports delivered in any order and at any time (a lost or
// delayed report is one delivered later), the planner re-planning on each — and every
// physical state reached is checked with the exact liveness oracle. With joint site safety no
// reachable state is dead; with the paper's choice (kNone) the same search finds dead ones.
#include "planner/sampling_planner.hpp"
#include "tests/support/reference_liveness.hpp"

#include <gtest/gtest.h>

#include <deque>
#include <map>
#include <set>
#include <tuple>
#include <vector>

namespace swarmbuild {
namespace {

using reference::CellSet;

struct ModelResult {
  std::size_t protocolStates = 0;  // distinct (physical, confirmed, outstanding) triples
  std::size_t physicalStates = 0;  // distinct physical states
  std::size_t deadStates = 0;      // physical states that can no longer be completed
  std::size_t stuckPlans = 0;      // plans that found no sequence
};

// The protocol state over the target's cells as bit masks (<= 64 cells): what is physically
// there, what the planner has confirmed (in order), and the outstanding sites (in order).
struct ProtocolState {
  uint64_t physical = 0;
  std::vector<int> confirmed;
  std::vector<int> outstanding;
  auto key() const { return std::tuple(physical, confirmed, outstanding); }
};

ModelResult check(const ShapeMap& target, SiteSafety safety, int sites, int samples) {
  const std::vector<Cell>& cells = target.cells();
  std::map<Cell, int> index;
  for (std::size_t i = 0; i < cells.size(); ++i) index[cells[i]] = static_cast<int>(i);
  const SamplingPlanner planner({samples, sites, SiteHeuristic::kRandom, 1, safety},
                                AttachmentRates::experimental());
  const bool joint = safety == SiteSafety::kJoint;

  ModelResult result;
  // The planner is deterministic given what it knows: the stage seed is a function of it.
  auto replan = [&](ProtocolState& s) {
    std::vector<Cell> built, outstanding;
    uint64_t seed = 0x9e3779b97f4a7c15ULL;
    for (int i : s.confirmed) {
      built.push_back(cells[static_cast<std::size_t>(i)]);
      seed = deriveSeed(seed, static_cast<uint64_t>(i));
    }
    for (int i : s.outstanding) {
      outstanding.push_back(cells[static_cast<std::size_t>(i)]);
      seed = deriveSeed(seed, static_cast<uint64_t>(100 + i));
    }
    const AssemblyState state(target, built);
    if (state.complete()) return;
    const StagePlan plan = planner.plan(state, seed, joint ? outstanding : std::vector<Cell>{});
    if (plan.status == PlanStatus::kStuck) ++result.stuckPlans;
    for (const Candidate& c : plan.sites) {
      const int i = index.at(c.cell);
      if (std::find(s.outstanding.begin(), s.outstanding.end(), i) == s.outstanding.end()) {
        s.outstanding.push_back(i);
      }
    }
  };

  reference::LivenessOracle oracle(target);
  std::map<uint64_t, bool> live;
  std::set<decltype(ProtocolState{}.key())> seen;
  std::deque<ProtocolState> queue;
  ProtocolState start;
  replan(start);
  queue.push_back(start);
  seen.insert(start.key());
  while (!queue.empty()) {
    const ProtocolState s = queue.front();
    queue.pop_front();
    if (!live.count(s.physical)) {
      CellSet present;
      for (std::size_t i = 0; i < cells.size(); ++i) {
        if (s.physical >> i & 1u) present.insert(cells[i]);
      }
      const bool isLive = oracle.isLive(present);
      live[s.physical] = isLive;
      if (!isLive) ++result.deadStates;
    }
    if (!live[s.physical]) continue;  // dead is absorbing; nothing more to learn from it
    CellSet present;
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (s.physical >> i & 1u) present.insert(cells[i]);
    }
    auto visit = [&](ProtocolState next) {
      if (seen.insert(next.key()).second) queue.push_back(std::move(next));
    };
    // A robot deposits on any outstanding site the rules allow now.
    for (int i : s.outstanding) {
      if (s.physical >> i & 1u) continue;
      if (!reference::legalPlacement(present, target, cells[static_cast<std::size_t>(i)])) {
        continue;
      }
      ProtocolState next = s;
      next.physical |= uint64_t{1} << i;
      visit(std::move(next));
    }
    // A report reaches the planner: any deposited, unconfirmed cube resting on what the
    // planner knows (others are held until then, which is the same as arriving later).
    CellSet known;
    for (int i : s.confirmed) known.insert(cells[static_cast<std::size_t>(i)]);
    for (std::size_t i = 0; i < cells.size(); ++i) {
      if (!(s.physical >> i & 1u)) continue;
      if (std::find(s.confirmed.begin(), s.confirmed.end(), static_cast<int>(i)) !=
          s.confirmed.end()) {
        continue;
      }
      if (reference::occupiedFaces(known, cells[i]) == 0) continue;
      ProtocolState next = s;
      next.confirmed.push_back(static_cast<int>(i));
      next.outstanding.erase(
          std::find(next.outstanding.begin(), next.outstanding.end(), static_cast<int>(i)));
      replan(next);
      visit(std::move(next));
    }
  }
  result.protocolStates = seen.size();
  result.physicalStates = live.size();
  return result;
}

ShapeMap fromCells(std::vector<Cell> cells, const char* name) { return ShapeMap(cells, name); }

std::vector<ShapeMap> smallShapes() {
  std::vector<ShapeMap> out;
  out.push_back(fromCells({{0, 0, 0}, {1, 0, 0}, {2, 0, 0}, {3, 0, 0}, {4, 0, 0}}, "row5"));
  std::vector<Cell> wall, floor, arch, cube;
  for (int x = 0; x < 4; ++x) {
    for (int z = 0; z < 2; ++z) wall.push_back({x, 0, z});
  }
  out.push_back(fromCells(wall, "wall4x2"));
  for (int x = 0; x < 3; ++x) {
    for (int y = 0; y < 3; ++y) floor.push_back({x, y, 0});
  }
  out.push_back(fromCells(floor, "floor3x3"));
  for (int z = 0; z < 2; ++z) {
    arch.push_back({0, 0, z});
    arch.push_back({3, 0, z});
  }
  for (int x = 0; x < 4; ++x) arch.push_back({x, 0, 2});
  out.push_back(fromCells(arch, "arch"));
  for (int x = 0; x < 2; ++x) {
    for (int y = 0; y < 2; ++y) {
      for (int z = 0; z < 2; ++z) cube.push_back({x, y, z});
    }
  }
  out.push_back(fromCells(cube, "cube2"));
  out.push_back(fromCells({{0, 0, 0},
                           {1, 0, 0},
                           {2, 0, 0},
                           {0, 1, 0},
                           {0, 2, 0},
                           {2, 1, 0},
                           {0, 0, 1},
                           {2, 0, 1},
                           {1, 0, 1}},
                          "corner"));
  return out;
}

TEST(SiteProtocolModelTest, NoInterleavingReachesADeadStateWithJointSafety) {
  for (const ShapeMap& shape : smallShapes()) {
    const ModelResult r = check(shape, SiteSafety::kJoint, 3, 12);
    EXPECT_EQ(r.deadStates, 0u) << shape.source();
    EXPECT_EQ(r.stuckPlans, 0u) << shape.source();
    EXPECT_GT(r.physicalStates, shape.size()) << shape.source() << ": too few states explored";
    RecordProperty(shape.source() + "_protocol_states", static_cast<int>(r.protocolStates));
    RecordProperty(shape.source() + "_physical_states", static_cast<int>(r.physicalStates));
  }
}

TEST(SiteProtocolModelTest, ThePapersSitesReachDeadStatesUnderTheSameInterleavings) {
  std::size_t shapesWithDeadStates = 0;
  for (const ShapeMap& shape : smallShapes()) {
    const ModelResult r = check(shape, SiteSafety::kNone, 3, 12);
    if (r.deadStates > 0) ++shapesWithDeadStates;
  }
  EXPECT_GE(shapesWithDeadStates, 4u);
}

}  // namespace
}  // namespace swarmbuild
