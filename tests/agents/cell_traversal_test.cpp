// The exact voxel traversal behind the motion validator, against two oracles: exact rational
// arithmetic on segments with dyadic coordinates (exact edge and corner passages included),
// and dense sampling with a geometric check on generic segments. Then the motion check itself
// (isSegmentFree) against the same oracles on random structures: crossing a cell that is not
// free is always caught.
#include "agents/cell_traversal.hpp"

#include "agents/climbable_space.hpp"
#include "planner/random.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <set>
#include <vector>

namespace swarmbuild {
namespace {

// Coordinates are multiples of 1/kScale, so the oracle works in exact integers.
constexpr int64_t kScale = 4;

// A non-negative fraction n / d, d > 0.
struct Fraction {
  int64_t n, d;
};
bool lessEqual(Fraction a, Fraction b) { return a.n * b.d <= b.n * a.d; }

// Exact oracle: does the closed segment A + t D, t in [0, 1] (scaled integers) touch the closed
// cube of cell k? Per axis the t-interval where the coordinate lies in [k - 1/2, k + 1/2].
bool touchesExactly(const int64_t a[3], const int64_t b[3], const int64_t k[3]) {
  Fraction lo{0, 1}, hi{1, 1};
  for (int axis = 0; axis < 3; ++axis) {
    const int64_t d = b[axis] - a[axis];
    const int64_t low = kScale * k[axis] - kScale / 2, high = kScale * k[axis] + kScale / 2;
    if (d == 0) {
      if (a[axis] < low || a[axis] > high) return false;
      continue;
    }
    // low <= a + t d <= high.
    Fraction t0 = d > 0 ? Fraction{low - a[axis], d} : Fraction{a[axis] - high, -d};
    Fraction t1 = d > 0 ? Fraction{high - a[axis], d} : Fraction{a[axis] - low, -d};
    if (!lessEqual(t0, lo)) lo = t0;
    if (lessEqual(t1, hi)) hi = t1;
  }
  return lessEqual(lo, hi);
}

// Exact oracle: does the segment enter the open cube of cell k (not merely touch it)?
bool entersExactly(const int64_t a[3], const int64_t b[3], const int64_t k[3]) {
  Fraction lo{0, 1}, hi{1, 1};
  for (int axis = 0; axis < 3; ++axis) {
    const int64_t d = b[axis] - a[axis];
    const int64_t low = kScale * k[axis] - kScale / 2, high = kScale * k[axis] + kScale / 2;
    if (d == 0) {
      if (a[axis] <= low || a[axis] >= high) return false;
      continue;
    }
    Fraction t0 = d > 0 ? Fraction{low - a[axis], d} : Fraction{a[axis] - high, -d};
    Fraction t1 = d > 0 ? Fraction{high - a[axis], d} : Fraction{a[axis] - low, -d};
    if (!lessEqual(t0, lo)) lo = t0;
    if (lessEqual(t1, hi)) hi = t1;
  }
  // Open intervals on the moving axes: the intersection must have a positive length.
  return !lessEqual(hi, lo);
}

std::vector<Cell> exactCells(const int64_t a[3], const int64_t b[3]) {
  std::vector<Cell> cells;
  int64_t from[3], to[3];
  for (int axis = 0; axis < 3; ++axis) {
    from[axis] = std::min(a[axis], b[axis]) / kScale - 2;
    to[axis] = std::max(a[axis], b[axis]) / kScale + 2;
  }
  int64_t k[3];
  for (k[0] = from[0]; k[0] <= to[0]; ++k[0]) {
    for (k[1] = from[1]; k[1] <= to[1]; ++k[1]) {
      for (k[2] = from[2]; k[2] <= to[2]; ++k[2]) {
        if (touchesExactly(a, b, k)) {
          cells.push_back(
              {static_cast<int32_t>(k[0]), static_cast<int32_t>(k[1]), static_cast<int32_t>(k[2])});
        }
      }
    }
  }
  return cells;  // canonical order: x, then y, then z
}

Eigen::Vector3d unscale(const int64_t p[3]) {
  return {static_cast<double>(p[0]) / kScale, static_cast<double>(p[1]) / kScale,
          static_cast<double>(p[2]) / kScale};
}

// A random point with coordinates multiples of 1/kScale in [-range, range]. Half of them lie
// on cell boundaries (k + 1/2) along each axis, so edge and corner passages are frequent.
void dyadicPoint(Rng& rng, int64_t range, int64_t p[3]) {
  for (int axis = 0; axis < 3; ++axis) {
    p[axis] =
        static_cast<int64_t>(rng.uniformBelow(static_cast<uint64_t>(2 * range * kScale + 1))) -
        range * kScale;
  }
}

TEST(CellTraversalTest, HandMadeFacesEdgesAndCorners) {
  // Centre to centre of face neighbours: those two cells only.
  EXPECT_EQ(cellsTouched({0, 0, 0}, {1, 0, 0}), (std::vector<Cell>{{0, 0, 0}, {1, 0, 0}}));
  // Through an edge: the four cells around it.
  EXPECT_EQ(cellsTouched({0, 0, 0}, {1, 1, 0}),
            (std::vector<Cell>{{0, 0, 0}, {0, 1, 0}, {1, 0, 0}, {1, 1, 0}}));
  // Through a corner: all eight around it.
  EXPECT_EQ(cellsTouched({0, 0, 0}, {1, 1, 1}).size(), std::size_t{8});
  // Along a face plane: the cells on both sides.
  EXPECT_EQ(cellsTouched({0, 0.5, 0}, {2, 0.5, 0}).size(), std::size_t{6});
  // A point: its cell, or every cell sharing the face, edge or corner it lies on.
  EXPECT_EQ(cellsTouched({0.2, 0.1, -0.3}, {0.2, 0.1, -0.3}), (std::vector<Cell>{{0, 0, 0}}));
  EXPECT_EQ(cellsTouched({0.5, 0, 0}, {0.5, 0, 0}).size(), std::size_t{2});
  EXPECT_EQ(cellsTouched({0.5, 0.5, 0}, {0.5, 0.5, 0}).size(), std::size_t{4});
  EXPECT_EQ(cellsTouched({0.5, 0.5, 0.5}, {0.5, 0.5, 0.5}).size(), std::size_t{8});
  // Near a corner but not through it: three cells, the corner's others not touched.
  EXPECT_EQ(cellsTouched({0, 0, 0}, {1, 1.01, 0}),
            (std::vector<Cell>{{0, 0, 0}, {0, 1, 0}, {1, 1, 0}}));
  // Backwards along every axis gives the same set.
  EXPECT_EQ(cellsTouched({2.3, -1.7, 0.9}, {-1.2, 0.4, -2.6}),
            cellsTouched({-1.2, 0.4, -2.6}, {2.3, -1.7, 0.9}));
}

TEST(CellTraversalTest, MatchesExactRationalOracleOnDyadicSegments) {
  Rng rng(3);
  int edgeOrCorner = 0;
  for (int trial = 0; trial < 4000; ++trial) {
    int64_t a[3], b[3];
    dyadicPoint(rng, 3, a);
    if (trial % 4 == 0) {
      // A diagonal through cell corners: equal steps on all axes from a corner-aligned point.
      const int64_t step = (static_cast<int64_t>(rng.uniformBelow(5)) + 1) * (kScale / 2);
      for (int axis = 0; axis < 3; ++axis) {
        a[axis] = a[axis] / (kScale / 2) * (kScale / 2);
        b[axis] = a[axis] + (rng.uniformBelow(2) ? step : -step);
      }
    } else {
      dyadicPoint(rng, 3, b);
    }
    const std::vector<Cell> expected = exactCells(a, b);
    const std::vector<Cell> dut = cellsTouched(unscale(a), unscale(b));
    ASSERT_EQ(dut, expected) << "segment " << unscale(a).transpose() << " -> "
                             << unscale(b).transpose();
    // Count the segments that touch some cell at an edge or corner only.
    for (int axis = 0; axis < 3; ++axis) {
      if ((a[axis] % (kScale / 2) == 0 && a[axis] % kScale != 0) ||
          (b[axis] % (kScale / 2) == 0 && b[axis] % kScale != 0)) {
        ++edgeOrCorner;
        break;
      }
    }
  }
  EXPECT_GT(edgeOrCorner, 1000);
}

TEST(CellTraversalTest, CoversDenseSamplesAndOnlyTouchesNearbyCells) {
  Rng rng(5);
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Vector3d a, b;
    for (int axis = 0; axis < 3; ++axis) {
      a[axis] = 8 * rng.uniform01() - 4;
      b[axis] = 8 * rng.uniform01() - 4;
    }
    const std::vector<Cell> dut = cellsTouched(a, b);
    const std::set<Cell> reported(dut.begin(), dut.end());
    ASSERT_EQ(reported.size(), dut.size()) << "a cell reported twice";
    // Every densely sampled point's cell is reported.
    constexpr int kSamples = 20000;
    for (int s = 0; s <= kSamples; ++s) {
      const Eigen::Vector3d p = a + (b - a) * (static_cast<double>(s) / kSamples);
      const Cell c{static_cast<int32_t>(std::floor(p.x() + 0.5)),
                   static_cast<int32_t>(std::floor(p.y() + 0.5)),
                   static_cast<int32_t>(std::floor(p.z() + 0.5))};
      ASSERT_TRUE(reported.contains(c)) << toString(c) << " missed at sample " << s;
    }
    // Every reported cell is touched: the segment comes within 1e-8 of its cube (a slab test
    // in long double with the cube grown by 1e-8).
    for (const Cell& c : dut) {
      long double lo = 0, hi = 1;
      const Eigen::Vector3d cc = centre(c);
      for (int axis = 0; axis < 3; ++axis) {
        const long double d = static_cast<long double>(b[axis]) - a[axis];
        const long double l = cc[axis] - 0.5L - 1e-8L, h = cc[axis] + 0.5L + 1e-8L;
        if (d == 0) {
          ASSERT_TRUE(a[axis] >= l && a[axis] <= h) << toString(c);
          continue;
        }
        long double t0 = (l - a[axis]) / d, t1 = (h - a[axis]) / d;
        if (t0 > t1) std::swap(t0, t1);
        lo = std::max(lo, t0);
        hi = std::min(hi, t1);
      }
      ASSERT_LE(lo, hi) << toString(c) << " reported but not touched";
    }
  }
}

TEST(SegmentFreeTest, CrossingACellThatIsNotFreeIsAlwaysCaught) {
  // Random cubes and robots in a small work area; random dyadic segments inside it.
  const WorkArea area({-3, -3, 0}, {3, 3, 4});
  Rng rng(9);
  int blocked = 0, blockedAtEdgeOrCornerOnly = 0, free = 0;
  for (int world = 0; world < 20; ++world) {
    ClimbableSpace space(area);
    for (int n = 0; n < 40; ++n) {
      space.setCube({static_cast<int32_t>(rng.uniformBelow(7)) - 3,
                     static_cast<int32_t>(rng.uniformBelow(7)) - 3,
                     static_cast<int32_t>(rng.uniformBelow(4))});
    }
    for (int n = 0; n < 5; ++n) {
      const Cell c{static_cast<int32_t>(rng.uniformBelow(7)) - 3,
                   static_cast<int32_t>(rng.uniformBelow(7)) - 3, 0};
      if (!space.hasCube(c) && !space.hasRobot(c)) space.setRobot(c, true);
    }
    for (int trial = 0; trial < 500; ++trial) {
      int64_t a[3], b[3];
      dyadicPoint(rng, 3, a);
      dyadicPoint(rng, 1, b);
      for (int axis = 0; axis < 3; ++axis) b[axis] += a[axis];  // short segments
      a[2] = std::abs(a[2]) % (4 * kScale);
      b[2] = std::abs(b[2]) % (4 * kScale);
      const std::vector<Cell> touched = exactCells(a, b);
      const bool expected =
          std::all_of(touched.begin(), touched.end(), [&](Cell c) { return space.isFree(c); });
      ASSERT_EQ(isSegmentFree(space, unscale(a), unscale(b)), expected)
          << unscale(a).transpose() << " -> " << unscale(b).transpose();
      if (expected) {
        ++free;
        continue;
      }
      ++blocked;
      // Blocked only by cells that the segment touches at an edge or a corner (or a face
      // plane it runs along) without entering them.
      bool onlyGrazing = true;
      for (const Cell& c : touched) {
        const int64_t k[3] = {c.x, c.y, c.z};
        if (!space.isFree(c) && entersExactly(a, b, k)) onlyGrazing = false;
      }
      if (onlyGrazing) ++blockedAtEdgeOrCornerOnly;
    }
  }
  EXPECT_GT(free, 500);
  EXPECT_GT(blocked, 500);
  EXPECT_GT(blockedAtEdgeOrCornerOnly, 20);  // the exact-contact cases were exercised
}

TEST(SegmentFreeTest, RejectsPointsThatAreNotFinite) {
  const ClimbableSpace space(WorkArea({0, 0, 0}, {2, 2, 2}));
  EXPECT_TRUE(isSegmentFree(space, {0, 0, 0}, {2, 2, 0}));
  EXPECT_FALSE(isSegmentFree(space, {0, 0, 0}, {NAN, 0, 0}));
  EXPECT_FALSE(isSegmentFree(space, {0, 0, 0}, {INFINITY, 0, 0}));
  EXPECT_FALSE(isSegmentFree(space, {0, 0, 0}, {0, 0, 1}));  // z = 1 is not climbable
}

}  // namespace
}  // namespace swarmbuild
