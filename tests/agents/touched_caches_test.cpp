// The caches a robot touches (agents/touched_caches.hpp): which holders count on hand-made cases
// (cubes and ground cells among the 26 neighbours that hold a cache, nothing else), and what a
// robot reads from them and which set decides a deposit, against a brute-force reading of every
// touched cache, with lossy deliveries so that neighbouring caches hold different sets.
#include "agents/touched_caches.hpp"

#include "agents/climbable_space.hpp"
#include "agents/structure_caches.hpp"
#include "agents/work_area.hpp"
#include "tests/support/sample_messages.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <set>
#include <tuple>
#include <vector>

namespace swarmbuild {
namespace {

// A work area over [-3, 3] x [-3, 3] x [0, 4] with a column at (0, 0) and a cube beside it.
const WorkArea kArea({-3, -3, 0}, {3, 3, 4});
const std::vector<Cell> kCubes{{0, 0, 0}, {0, 0, 1}, {1, 0, 0}};

void addGroundHolders(StructureCaches& caches) {
  for (int x = kArea.min().x; x <= kArea.max().x; ++x) {
    for (int y = kArea.min().y; y <= kArea.max().y; ++y) caches.addHolder({x, y, -1}, 0);
  }
}

using support::siteSet;

TEST(TouchedCachesTest, HoldersAreTheCubesAndGroundCellsAroundThatHoldACache) {
  const ClimbableSpace space(kArea, kCubes);
  StructureCaches caches(1, {});
  addGroundHolders(caches);
  caches.addHolder({0, 0, 0}, 0);
  caches.addHolder({0, 0, 1}, 0);
  caches.addHolder({0, 2, 2}, 0);  // a cache with no cube under it is not touched
  // (1, 0, 0) is a cube without a cache.
  const TouchedCaches dut(space, caches);
  EXPECT_EQ(dut.holders({0, 1, 1}), (std::vector<Cell>{{0, 0, 0}, {0, 0, 1}}));
  // On the ground: the nine ground cells under and around it, in (z, y, x) order.
  EXPECT_EQ(dut.holders({2, 2, 0}), (std::vector<Cell>{{1, 1, -1},
                                                       {2, 1, -1},
                                                       {3, 1, -1},
                                                       {1, 2, -1},
                                                       {2, 2, -1},
                                                       {3, 2, -1},
                                                       {1, 3, -1},
                                                       {2, 3, -1},
                                                       {3, 3, -1}}));
  // At the corner of the work area: the ground outside it holds no cache.
  EXPECT_EQ(dut.holders({3, 3, 0}),
            (std::vector<Cell>{{2, 2, -1}, {3, 2, -1}, {2, 3, -1}, {3, 3, -1}}));
  // Next to the column on the ground: the ground and the two cubes of the column.
  EXPECT_EQ(dut.holders({-1, 0, 0}), (std::vector<Cell>{{-2, -1, -1},
                                                        {-1, -1, -1},
                                                        {0, -1, -1},
                                                        {-2, 0, -1},
                                                        {-1, 0, -1},
                                                        {0, 0, -1},
                                                        {-2, 1, -1},
                                                        {-1, 1, -1},
                                                        {0, 1, -1},
                                                        {0, 0, 0},
                                                        {0, 0, 1}}));
}

TEST(TouchedCachesTest, NothingIsReadWhenNoTouchedCacheHoldsASet) {
  const ClimbableSpace space(kArea, kCubes);
  StructureCaches caches(1, {300, 2, 0, 0});
  addGroundHolders(caches);
  for (const Cell& c : kCubes) caches.addHolder(c, 0);
  const TouchedCaches dut(space, caches);
  EXPECT_TRUE(dut.sightings({0, 1, 1}, 0).empty());
  EXPECT_EQ(dut.freshest({0, 1, 1}, 0).sites, nullptr);
  int64_t sent = 0;
  int64_t lost = 0;
  caches.publish(0, siteSet(0, 0, {{1, 1, 0}}), sent, lost);
  EXPECT_EQ(dut.sightings({0, 1, 1}, fromSeconds(10)).size(), 1u);
  // Once its lease has run out, the set is read nowhere.
  EXPECT_TRUE(dut.sightings({0, 1, 1}, fromSeconds(300)).empty());
  EXPECT_EQ(dut.freshest({0, 1, 1}, fromSeconds(300)).sites, nullptr);
}

// With half the deliveries lost, neighbouring caches hold different sets: every free cell's
// reading is checked against every touched cache read one by one.
TEST(TouchedCachesTest, ReadsWhatEachTouchedCacheKeepsOncePerSet) {
  const ClimbableSpace space(kArea, kCubes);
  const int radius = 2;
  const double leaseSeconds = 300;
  StructureCaches caches(7, {leaseSeconds, radius, 0.5, 0});
  addGroundHolders(caches);
  for (const Cell& c : kCubes) caches.addHolder(c, 0);
  int64_t sent = 0;
  int64_t lost = 0;
  const std::vector<std::vector<Cell>> sites{{{1, 1, 0}, {-3, -3, 0}},
                                             {{0, 1, 0}, {3, 3, 0}, {0, 0, 2}},
                                             {{-1, 0, 0}, {2, -2, 0}},
                                             {{1, 0, 1}, {0, 1, 0}},
                                             {{-2, 2, 0}, {1, 1, 0}, {3, -3, 0}}};
  for (std::size_t e = 0; e < sites.size(); ++e) {
    const SimTime t = fromSeconds(static_cast<double>(e));
    caches.publish(t, siteSet(static_cast<int64_t>(e), t, sites[e]), sent, lost);
  }
  ASSERT_GT(lost, 0);
  const TouchedCaches dut(space, caches);
  const SimTime now = fromSeconds(10);
  int cellsReadingTwoSets = 0;
  int sitesOutOfRadius = 0;
  for (const Cell& cell : space.freeCells()) {
    const std::vector<Cell> holders = dut.holders(cell);
    // Brute force: a site is read once per distinct set for which some touched cache holding
    // that set keeps it.
    std::set<std::tuple<const SiteSet*, Cell>> expected;
    std::set<const SiteSet*> sets;
    const SiteSet* newest = nullptr;
    Cell newestHolder;
    for (const Cell& h : holders) {
      const SiteSet* s = caches.freshest(h, now);
      if (!s) continue;
      sets.insert(s);
      if (!newest || s->epoch > newest->epoch) {
        newest = s;
        newestHolder = h;
      }
      for (const Candidate& c : s->sites) {
        if (chebyshev(h, c.cell) <= radius) {
          expected.insert({s, c.cell});
        } else {
          ++sitesOutOfRadius;
        }
      }
    }
    if (sets.size() >= 2) ++cellsReadingTwoSets;
    std::vector<std::tuple<SimTime, Cell>> want;
    for (const auto& [s, site] : expected)
      want.emplace_back(s->utime + fromSeconds(leaseSeconds), site);
    std::vector<std::tuple<SimTime, Cell>> got;
    for (const SiteSighting& sighting : dut.sightings(cell, now)) {
      got.emplace_back(sighting.leaseEnd, sighting.site);
    }
    std::sort(want.begin(), want.end());
    std::sort(got.begin(), got.end());
    EXPECT_EQ(got, want) << "at " << toString(cell);
    const TouchedCaches::Freshest freshest = dut.freshest(cell, now);
    EXPECT_EQ(freshest.sites, newest) << "at " << toString(cell);
    if (newest) {
      EXPECT_EQ(freshest.holder, newestHolder) << "at " << toString(cell);
    }
  }
  // The case is one that can fail: cells read several sets, and radii leave sites out.
  EXPECT_GT(cellsReadingTwoSets, 10);
  EXPECT_GT(sitesOutOfRadius, 10);
}

}  // namespace
}  // namespace swarmbuild
