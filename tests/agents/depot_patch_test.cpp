// The depot's patch of substrate (agents/depot_patch.hpp) and the "waiting" controller's rule:
// the marks count robots out and fade; the notes keep sites until their lease ends; and the
// robot's decision in the depot changes only with what it reads there.
#include "agents/depot_patch.hpp"

#include "agents/robot_controller.hpp"
#include "agents/structure_caches.hpp"
#include "tests/support/sample_messages.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace swarmbuild {
namespace {

using support::siteSet;

constexpr DepotPatch::Mark kToSite = DepotPatch::Mark::kToSite;
constexpr DepotPatch::Mark kExploring = DepotPatch::Mark::kExploring;

TEST(DepotPatchTest, MarksCountRobotsOutAndFade) {
  DepotPatch dut({0, 0, 0}, 4, fromSeconds(100));
  dut.markLeaving(fromSeconds(0), kToSite);
  dut.markLeaving(fromSeconds(10), kToSite);
  dut.markLeaving(fromSeconds(15), kExploring);
  dut.markLeaving(fromSeconds(20), kToSite);
  EXPECT_EQ(dut.marks(fromSeconds(20), kToSite), 3);
  EXPECT_EQ(dut.marks(fromSeconds(20), kExploring), 1);
  dut.markReturn(fromSeconds(30), kToSite);  // rubs out the oldest of its kind
  EXPECT_EQ(dut.marks(fromSeconds(30), kToSite), 2);
  EXPECT_EQ(dut.marks(fromSeconds(30), kExploring), 1);
  EXPECT_EQ(dut.marks(fromSeconds(109), kToSite), 2);
  EXPECT_EQ(dut.marks(fromSeconds(110), kToSite), 1);  // the mark made at 10 s has faded
  EXPECT_EQ(dut.marks(fromSeconds(115), kExploring), 0);
  EXPECT_EQ(dut.marks(fromSeconds(120), kToSite), 0);
  dut.markReturn(fromSeconds(130), kToSite);  // nothing left to rub out
  EXPECT_EQ(dut.marks(fromSeconds(130), kToSite), 0);
  dut.markLeaving(fromSeconds(140), kToSite);
  EXPECT_EQ(dut.marks(fromSeconds(140), kToSite), 1);
}

TEST(DepotPatchTest, NotesLastAsLongAsTheLease) {
  DepotPatch dut({0, 0, 0}, 1, fromSeconds(100));
  const std::vector<SiteSighting> first{{{5, 5, 0}, fromSeconds(50)}, {{6, 5, 0}, fromSeconds(80)}};
  dut.writeNotes(first, fromSeconds(0));
  const StructureCaches caches(1, {});
  EXPECT_EQ(dut.read(caches, fromSeconds(10)).notes.size(), 2u);
  EXPECT_EQ(dut.read(caches, fromSeconds(60)).notes.size(), 1u);
  const std::vector<SiteSighting> renewed{{{5, 5, 0}, fromSeconds(200)}};
  dut.writeNotes(renewed, fromSeconds(60));
  const DepotReading later = dut.read(caches, fromSeconds(150));
  ASSERT_EQ(later.notes.size(), 1u);
  EXPECT_EQ(later.notes[0].site, (Cell{5, 5, 0}));
  EXPECT_EQ(later.notes[0].leaseEnd, fromSeconds(200));
  EXPECT_EQ(later.sitesPromoted, 0);  // the patch's ground cell holds no cache here
}

// Two worlds that differ only in what a robot in depot 0 cannot sense: another depot's marks and
// notes, and caches far from the door. Same reading, same decision; one more mark in its own
// patch changes the decision (so the test can fail).
TEST(DepotPatchTest, TheWaitingRuleReadsOnlyTheRobotsOwnPatch) {
  const Cell door{0, 0, 0};
  const StructureCaches::Config config{300, 3, 0, 0.5};
  auto world = [&](bool farBusy) {
    struct World {
      StructureCaches caches;
      DepotPatch own, other;
    };
    World w{StructureCaches(7, config), DepotPatch(door, 2, fromSeconds(900)),
            DepotPatch({30, 0, 0}, 2, fromSeconds(900))};
    w.caches.addHolder(w.own.substrate(), 0);
    w.caches.addHolder(w.other.substrate(), 0);
    if (farBusy) {
      // Cubes far from the door, placed later, with caches of their own.
      for (int x = 20; x < 30; ++x) w.caches.addHolder({x, 10, 0}, fromSeconds(5));
    }
    int64_t sent = 0, lost = 0;
    w.caches.publish(fromSeconds(1), siteSet(0, fromSeconds(1), {{10, 10, 0}, {11, 10, 0}}), sent,
                     lost);
    for (int i = 0; i < 3; ++i) w.own.markLeaving(fromSeconds(2 + i), kToSite);
    w.own.markLeaving(fromSeconds(6), kExploring);
    if (farBusy) {
      for (int i = 0; i < 40; ++i) w.other.markLeaving(fromSeconds(2 + i), kToSite);
      const std::vector<SiteSighting> far{{{25, 10, 0}, fromSeconds(400)}};
      w.other.writeNotes(far, fromSeconds(30));
    }
    return w;
  };
  auto quiet = world(false);
  auto busy = world(true);
  const SimTime now = fromSeconds(60);
  const DepotReading a = quiet.own.read(quiet.caches, now);
  const DepotReading b = busy.own.read(busy.caches, now);
  EXPECT_EQ(a.sitesPromoted, 2);
  EXPECT_EQ(a.sitesPromoted, b.sitesPromoted);
  EXPECT_EQ(a.robotsOut, 3);
  EXPECT_EQ(a.robotsOut, b.robotsOut);
  EXPECT_EQ(a.explorersOut, 1);
  EXPECT_EQ(a.explorersOut, b.explorersOut);
  EXPECT_EQ(a.depots, b.depots);
  EXPECT_EQ(a.notes.size(), b.notes.size());

  ControllerConfig cc;
  cc.robotsPerSite = 4;  // 4 x 2 sites / 2 depots: 4 robots out of this depot
  // A robot that knows a site (it remembers one from an earlier trip).
  const std::vector<SiteSighting> known{{{10, 10, 0}, fromSeconds(301)}};
  const auto decideIn = [&](DepotPatch& patch, const StructureCaches& caches) {
    auto dut = makeController("waiting", cc);
    dut->sense({fromSeconds(50), door, 0}, known, [](Cell) { return false; });
    return dut->inDepot(patch.read(caches, now));
  };
  EXPECT_EQ(decideIn(quiet.own, quiet.caches), 0);  // 3 out of 4: it leaves
  EXPECT_EQ(decideIn(busy.own, busy.caches), 0);
  busy.own.markLeaving(fromSeconds(50), kToSite);  // one more robot out of its own depot
  EXPECT_EQ(decideIn(busy.own, busy.caches), fromSeconds(cc.depotWaitSeconds));
  EXPECT_EQ(decideIn(quiet.own, quiet.caches), 0);
  // The other controllers never wait.
  EXPECT_EQ(makeController("nearest", cc)->inDepot(busy.own.read(busy.caches, now)), 0);
  EXPECT_EQ(makeController("oldest", cc)->inDepot(busy.own.read(busy.caches, now)), 0);
}

TEST(DepotPatchTest, KnowingNoSiteOneRobotPerDepotGoesOutToLook) {
  DepotPatch dut({0, 0, 0}, 10, fromSeconds(900));
  const StructureCaches caches(1, {});
  ControllerConfig cc;
  auto waiting = makeController("waiting", cc);
  EXPECT_EQ(waiting->inDepot(dut.read(caches, 0)), 0);
  dut.markLeaving(0, kToSite);  // robots out to sites do not hold back a searcher
  EXPECT_EQ(waiting->inDepot(dut.read(caches, 0)), 0);
  dut.markLeaving(0, kExploring);
  EXPECT_GT(waiting->inDepot(dut.read(caches, 0)), 0);
  // In a patch where a searcher is out, a note tells it where to go: it leaves for the site.
  DepotPatch noted({0, 0, 0}, 10, fromSeconds(900));
  noted.markLeaving(0, kExploring);
  EXPECT_GT(makeController("waiting", cc)->inDepot(noted.read(caches, 0)), 0);
  const std::vector<SiteSighting> note{{{3, 3, 0}, fromSeconds(300)}};
  noted.writeNotes(note, 0);
  EXPECT_EQ(makeController("waiting", cc)->inDepot(noted.read(caches, 0)), 0);
}

// A robot waiting in a depot learns the notes each time robots write them, and again in every
// stay, though nobody wrote since: out on the work area it may have forgotten them.
TEST(DepotPatchTest, AWaitingRobotLearnsEachWritingOfTheNotesAndAgainAfterATrip) {
  DepotPatch patch({0, 0, 0}, 10, fromSeconds(900));
  patch.markLeaving(0, kExploring);  // a searcher is out: knowing no site, a robot waits
  const StructureCaches caches(1, {});
  auto waiting = makeController("waiting", ControllerConfig{});
  EXPECT_GT(waiting->inDepot(patch.read(caches, 0)), 0);
  EXPECT_FALSE(waiting->remembersAny(0));
  EXPECT_EQ(patch.read(caches, 0).noteWrites, 0U);
  EXPECT_EQ(patch.read(caches, 0).door, (Cell{0, 0, 0}));

  const std::vector<SiteSighting> note{{{3, 3, 0}, fromSeconds(300)}};
  patch.writeNotes(note, fromSeconds(10));
  EXPECT_EQ(patch.read(caches, fromSeconds(10)).noteWrites, 1U);
  EXPECT_EQ(waiting->inDepot(patch.read(caches, fromSeconds(10))), 0);  // it leaves for the site
  EXPECT_TRUE(waiting->remembersAny(fromSeconds(10)));

  // Out on the work area it sees the site built and forgets it; back in the same patch, unwritten
  // since, it reads the note again.
  const RobotSenses out{fromSeconds(20), {1, 0, 0}, fromSeconds(20)};
  waiting->beginTrip(out);
  waiting->sense(out, {}, [](Cell) { return true; });
  EXPECT_FALSE(waiting->remembersAny(fromSeconds(20)));
  EXPECT_EQ(patch.read(caches, fromSeconds(30)).noteWrites, 1U);
  waiting->inDepot(patch.read(caches, fromSeconds(30)));
  EXPECT_TRUE(waiting->remembersAny(fromSeconds(30)));
}

}  // namespace
}  // namespace swarmbuild
