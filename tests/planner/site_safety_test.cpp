// Joint site safety (DESIGN.md section 3): the certificate of JointSiteSet checked by brute
// force against the exact liveness oracle, on hand-made cases and on random small states.
#include "planner/site_safety.hpp"

#include "maps/error.hpp"
#include "planner/sampling_planner.hpp"
#include "tests/support/random_shapes.hpp"
#include "tests/support/reference_liveness.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <set>

namespace swarmbuild {
namespace {

using reference::CellSet;
using reference::LivenessOracle;

ShapeMap row(int n) {
  std::vector<Cell> cells;
  for (int x = 0; x < n; ++x) cells.push_back({x, 0, 0});
  return ShapeMap(cells, "row");
}

CellSet withCells(const AssemblyState& state, const std::vector<Cell>& extra) {
  CellSet s(state.assembled().begin(), state.assembled().end());
  s.insert(extra.begin(), extra.end());
  return s;
}

// Every subset of `sites` on top of `state` is live, by the exact oracle. Returns the first
// dead subset found, if any.
std::optional<std::vector<Cell>> deadSubset(const AssemblyState& state,
                                            const std::vector<Cell>& sites) {
  LivenessOracle oracle(state.target());
  for (uint32_t mask = 0; mask < (1u << sites.size()); ++mask) {
    std::vector<Cell> subset;
    for (std::size_t i = 0; i < sites.size(); ++i) {
      if (mask >> i & 1u) subset.push_back(sites[i]);
    }
    if (!oracle.isLive(withCells(state, subset))) return subset;
  }
  return std::nullopt;
}

// A random legally built partial state of a random small shape.
AssemblyState randomState(Rng& rng, int cubes, int side) {
  const ShapeMap shape = test_support::randomShape(rng, cubes, side, "random");
  AssemblyState empty(shape);  // not const: returned by move
  const std::optional<std::vector<Cell>> order = findCompletion(empty, rng.next(), 16);
  if (!order) return empty;
  const std::size_t built = rng.uniformBelow(order->size());
  return AssemblyState(shape, std::vector<Cell>(order->begin(), order->begin() + built));
}

TEST(SiteSafetyTest, ParsesTheSwitch) {
  EXPECT_EQ(parseSiteSafety("none"), SiteSafety::kNone);
  EXPECT_EQ(parseSiteSafety("joint"), SiteSafety::kJoint);
  EXPECT_EQ(toString(SiteSafety::kJoint), "joint");
  try {
    parseSiteSafety("safe");
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "--site-safety safe: expected none or joint");
  }
}

TEST(SiteSafetyTest, BothEndsOfARowAreEachSafeButNotTogether) {
  const AssemblyState state(row(3));
  const Cell a{0, 0, 0}, c{2, 0, 0};
  EXPECT_TRUE(certifyJointlySafe(state, {a}, 1).safe);
  EXPECT_TRUE(certifyJointlySafe(state, {c}, 1).safe);
  const SafetyCertificate both = certifyJointlySafe(state, {a, c}, 1);
  EXPECT_FALSE(both.safe);
  EXPECT_EQ(both.reason,
            "site (2, 0, 0): leaves a gap of 1 cell before (0, 0, 0) that could never be filled");
  // The oracle agrees: with both ends filled the middle can never be inserted.
  LivenessOracle oracle(state.target());
  EXPECT_FALSE(oracle.isLive({a, c}));
  EXPECT_TRUE(oracle.isLive({a}));
}

TEST(SiteSafetyTest, NeighboursInARowAreSafeTogether) {
  const AssemblyState state(row(3));
  const SafetyCertificate cert = certifyJointlySafe(state, {{0, 0, 0}, {1, 0, 0}}, 1);
  EXPECT_TRUE(cert.safe) << cert.reason;
  EXPECT_EQ(cert.completion, (std::vector<Cell>{{2, 0, 0}}));
  EXPECT_FALSE(deadSubset(state, {{0, 0, 0}, {1, 0, 0}}));
}

TEST(SiteSafetyTest, TheGroundClosesAGap) {
  // Two columns of three; the right one built. A cube at the top of the left column would
  // leave the two cells under it between it and the ground.
  std::vector<Cell> cells, right;
  for (int z = 0; z < 3; ++z) {
    cells.push_back({0, 0, z});
    cells.push_back({1, 0, z});
    right.push_back({1, 0, z});
  }
  const AssemblyState state(ShapeMap(cells, "columns"), right);
  JointSiteSet dut(state, {});
  EXPECT_EQ(dut.tryAdd({0, 0, 2}),
            "leaves a gap of 2 cells before (0, 0, -1) that could never be filled");
  EXPECT_EQ(dut.tryAdd({0, 0, 0}), std::nullopt);
  // (0,0,1) touches the built column, so it may come first and wedge (0,0,0) on the ground.
  EXPECT_EQ(dut.tryAdd({0, 0, 1}), "would wedge the site at (0, 0, 0)");
  EXPECT_EQ(dut.added(), (std::vector<Cell>{{0, 0, 0}}));
  LivenessOracle oracle(state.target());
  std::vector<Cell> wedged = right;
  wedged.push_back({0, 0, 1});
  EXPECT_FALSE(oracle.isLive(CellSet(wedged.begin(), wedged.end())));
}

TEST(SiteSafetyTest, ASiteMayNotWedgeAnother) {
  // A row of four with the first built: (1) and (3) each fine, (2) between two sites not.
  const AssemblyState state(row(4), {{0, 0, 0}});
  JointSiteSet dut(state, {{1, 0, 0}});
  EXPECT_EQ(dut.tryAdd({3, 0, 0}),
            "leaves a gap of 1 cell before (1, 0, 0) that could never be filled");
  // (2) could be filled before (1), which would then sit between (0) and (2).
  EXPECT_EQ(dut.tryAdd({2, 0, 0}), "would wedge the site at (1, 0, 0)");
  EXPECT_EQ(dut.all(), (std::vector<Cell>{{1, 0, 0}}));
  // Built up to (1), the rest of the row is a chain of safe sites: each end is open.
  const AssemblyState longer(row(4), {{0, 0, 0}, {1, 0, 0}});
  JointSiteSet chain(longer, {{2, 0, 0}});
  EXPECT_EQ(chain.tryAdd({3, 0, 0}), "would wedge the site at (2, 0, 0)");
}

TEST(SiteSafetyTest, RejectsWhatIsNotAnEmptyTargetCell) {
  const AssemblyState state(row(3), {{0, 0, 0}});
  JointSiteSet dut(state, {});
  EXPECT_EQ(dut.tryAdd({0, 0, 0}), "already built or already a site");
  EXPECT_EQ(dut.tryAdd({5, 0, 0}), "not in the target");
  EXPECT_EQ(dut.tryAdd({1, 0, 1}), "not in the target");
  try {
    JointSiteSet bad(state, {{0, 0, 0}});
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_STREQ(e.what(), "outstanding site (0, 0, 0) is not an empty cell of the target");
  }
}

// The certificate is sound: on random small states, whenever a set of legal sites is
// certified, every subset of it leaves a live state (exact oracle). And a line gap really is
// fatal. The counts make sure the test is not vacuous.
TEST(SiteSafetyTest, CertifiedSetsAreSafeByBruteForce) {
  Rng rng(2024);
  int certified = 0, refused = 0, refusedAndUnsafe = 0, gapsChecked = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const AssemblyState state = randomState(rng, 6 + static_cast<int>(rng.uniformBelow(6)), 4);
    std::vector<Cell> legal;
    for (const Cell& c : state.target().cells()) {
      if (state.checkPlacement(c) == PlacementVerdict::kLegal) legal.push_back(c);
    }
    if (legal.size() < 2) continue;
    // A random set of 2-4 legal sites.
    for (std::size_t i = 0; i < legal.size(); ++i) {
      std::swap(legal[i], legal[i + rng.uniformBelow(legal.size() - i)]);
    }
    legal.resize(std::min<std::size_t>(legal.size(), 2 + rng.uniformBelow(3)));
    const SafetyCertificate cert = certifyJointlySafe(state, legal, rng.next());
    const std::optional<std::vector<Cell>> dead = deadSubset(state, legal);
    if (cert.safe) {
      ++certified;
      EXPECT_FALSE(dead) << "trial " << trial << ": certified, yet a subset is dead";
    } else {
      ++refused;
      if (dead) ++refusedAndUnsafe;
      if (cert.reason.find("gap") != std::string::npos) {
        // The cells up to the one refused, all filled, leave a gap nobody can fill.
        JointSiteSet set(state, {});
        std::vector<Cell> upTo;
        for (const Cell& c : legal) {
          upTo.push_back(c);
          if (set.tryAdd(c)) break;
        }
        LivenessOracle oracle(state.target());
        EXPECT_FALSE(oracle.isLive(withCells(state, upTo))) << "trial " << trial;
        ++gapsChecked;
      }
    }
  }
  EXPECT_GT(certified, 50);
  EXPECT_GT(refusedAndUnsafe, 10);
  EXPECT_GT(gapsChecked, 5);
  RecordProperty("certified", certified);
  RecordProperty("refused", refused);
  RecordProperty("refused_and_unsafe", refusedAndUnsafe);
}

// The planner's joint sites, with and without outstanding ones, pass the brute force too; the
// paper's choice (kNone) is found to be fatal on the same kind of states.
TEST(SiteSafetyTest, JointPlansAreSafeAndThePapersAreNot) {
  Rng rng(77);
  PlannerConfig joint{30, 4, SiteHeuristic::kRandom, 1, SiteSafety::kJoint};
  PlannerConfig none = joint;
  none.siteSafety = SiteSafety::kNone;
  const SamplingPlanner safePlanner(joint, AttachmentRates::experimental());
  const SamplingPlanner paperPlanner(none, AttachmentRates::experimental());
  int checked = 0, withOutstanding = 0, paperDead = 0;
  for (int trial = 0; trial < 150; ++trial) {
    const AssemblyState state = randomState(rng, 8 + static_cast<int>(rng.uniformBelow(6)), 4);
    if (state.complete()) continue;
    const StagePlan first = safePlanner.plan(state, rng.next());
    ASSERT_EQ(first.status, PlanStatus::kOk);
    std::vector<Cell> sites;
    for (const Candidate& c : first.sites) sites.push_back(c.cell);
    EXPECT_FALSE(deadSubset(state, sites)) << "trial " << trial;
    ++checked;
    // Half of them still outstanding: the next plan must be safe together with them.
    std::vector<Cell> outstanding(sites.begin(), sites.begin() + (sites.size() + 1) / 2);
    if (outstanding.size() < sites.size()) {
      const StagePlan next = safePlanner.plan(state, rng.next(), outstanding);
      std::vector<Cell> together = outstanding;
      for (const Candidate& c : next.sites) together.push_back(c.cell);
      EXPECT_EQ(next.outstanding, static_cast<int>(outstanding.size()));
      EXPECT_FALSE(deadSubset(state, together)) << "trial " << trial;
      ++withOutstanding;
    }
    const StagePlan paper = paperPlanner.plan(state, rng.next());
    std::vector<Cell> paperSites;
    for (const Candidate& c : paper.sites) paperSites.push_back(c.cell);
    if (deadSubset(state, paperSites)) ++paperDead;
  }
  EXPECT_GT(checked, 100);
  EXPECT_GT(withOutstanding, 50);
  EXPECT_GT(paperDead, 5) << "the paper's site sets should be fatal together at times";
}

TEST(SiteSafetyTest, OutstandingSitesAreNotPromotedAgain) {
  const AssemblyState state(row(6));
  const SamplingPlanner dut({40, 4, SiteHeuristic::kQuickest, 1, SiteSafety::kJoint},
                            AttachmentRates::experimental());
  const StagePlan plan = dut.plan(state, 3, {{0, 0, 0}});
  for (const Candidate& c : plan.sites) EXPECT_NE(c.cell, (Cell{0, 0, 0}));
  std::vector<Cell> together = {{0, 0, 0}};
  for (const Candidate& c : plan.sites) together.push_back(c.cell);
  EXPECT_FALSE(deadSubset(state, together));
  EXPECT_GE(plan.sites.size(), 1u);
}

}  // namespace
}  // namespace swarmbuild
