// Pictures of a run: the moment rebuilt from the log alone, the scene of it, the picture
// rendered offscreen, and the `render` command.
#include "world/view/run_snapshot.hpp"
#include "world/view/scene_builder.hpp"

#include "maps/builtin_shapes.hpp"
#include "maps/error.hpp"
#include "tests/support/program.hpp"
#include "tests/support/scratch_dir.hpp"
#include "world/bus/event_log.hpp"
#include "world/online_assembly.hpp"

#include <gtest/gtest.h>
#include <mrpt/img/color_maps.h>
#include <mrpt/opengl/CSetOfTriangles.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <set>
#include <string>
#include <vector>

namespace swarmbuild {
namespace {

namespace fs = std::filesystem;
using support::ScratchDir;

// An `assemble` run of `shape` logged to DIR/events.lcm; its messages kept too.
struct LoggedAssembly {
  AssemblyRun run;
  std::vector<SiteSet> siteSets;
};

LoggedAssembly logAssembly(const fs::path& dir, const std::string& shape, uint64_t seed,
                           const std::vector<std::pair<SimTime, Message>>& extra = {}) {
  LoggedAssembly out;
  EventLogWriter log((dir / "events.lcm").string());
  AssemblyWatch watch;
  std::size_t next = 0;  // `extra` (in time order) goes in where its times fall
  watch.onMessage = [&](SimTime t, const Message& m) {
    for (; next < extra.size() && extra[next].first < t; ++next) {
      log.write(extra[next].first, extra[next].second);
    }
    log.write(t, m);
    if (const auto* s = std::get_if<SiteSet>(&m)) out.siteSets.push_back(*s);
  };
  GillespieArrivals arrivals;
  const AttachmentRates rates = AttachmentRates::experimental();
  PlannerConfig config;
  config.threads = 1;
  OnlineAssembly assembly(AssemblyState(loadBuiltinShape(*findBuiltinShape(shape))),
                          SamplingPlanner(config, rates), rates, arrivals, seed);
  out.run = assembly.run(watch);
  for (; next < extra.size(); ++next) log.write(extra[next].first, extra[next].second);
  log.flush();
  return out;
}

TEST(RunSnapshotTest, AMomentHoldsWhatWasBuiltAndPromotedByThen) {
  ScratchDir dir("view");
  const LoggedAssembly logged = logAssembly(dir.path(), "wall", 3);
  ASSERT_TRUE(logged.run.complete);
  const PlacementRecord& eleventh = logged.run.placements[10];
  // Just before the 11th cube: ten built, the sites of the stage that the 11th filled.
  const RunSnapshot before = snapshotAt(dir.path().string(), toSeconds(eleventh.t - 1));
  ASSERT_EQ(before.built.size(), 10u);
  for (std::size_t i = 0; i < 10; ++i) {
    EXPECT_EQ(before.built[i].cell, logged.run.placements[i].cell) << i;
    EXPECT_EQ(before.built[i].t, logged.run.placements[i].t) << i;
    EXPECT_FALSE(before.built[i].initial);
  }
  std::vector<Cell> promoted;
  for (const Candidate& c : logged.siteSets[10].sites) promoted.push_back(c.cell);
  EXPECT_EQ(before.sites, promoted);
  EXPECT_NE(std::find(before.sites.begin(), before.sites.end(), eleventh.cell), before.sites.end());
  EXPECT_EQ(before.target.size(), 32u);
  EXPECT_EQ(before.shape, "wall");
  EXPECT_EQ(before.command, "assemble");  // no summary.json: the planner node's name

  // The default moment is the end: everything built, nothing promoted.
  const RunSnapshot end = snapshotAt((dir.path() / "events.lcm").string());
  EXPECT_EQ(end.at, logged.run.totalTime);
  EXPECT_EQ(end.end, logged.run.totalTime);
  EXPECT_EQ(end.built.size(), 32u);
  EXPECT_TRUE(end.sites.empty());
}

TEST(RunSnapshotTest, ManyMomentsInOnePassAreThoseRebuiltOneByOne) {
  ScratchDir dir("view");
  logAssembly(dir.path(), "wall", 5);
  const RunLog log(dir.path().string());
  std::vector<SimTime> times;
  for (int i = 0; i <= 8; ++i) times.push_back(log.end() * i / 8);
  const std::vector<RunSnapshot> moments = log.at(times);
  ASSERT_EQ(moments.size(), times.size());
  std::size_t built = 0;
  for (std::size_t i = 0; i < times.size(); ++i) {
    const RunSnapshot one = log.at(toSeconds(times[i]));
    EXPECT_EQ(moments[i].at, times[i]);
    ASSERT_EQ(moments[i].built.size(), one.built.size()) << i;
    for (std::size_t j = 0; j < one.built.size(); ++j) {
      EXPECT_EQ(moments[i].built[j].cell, one.built[j].cell);
    }
    EXPECT_EQ(moments[i].sites, one.sites) << i;
    EXPECT_GE(moments[i].built.size(), built);
    built = moments[i].built.size();
  }
  EXPECT_EQ(moments.front().built.size(), 0u);
  EXPECT_EQ(moments.back().built.size(), 32u);
}

TEST(RunSnapshotTest, ATimePastTheEndOrAMissingLogIsAnError) {
  ScratchDir dir("view");
  const LoggedAssembly logged = logAssembly(dir.path(), "wall", 3);
  const double end = toSeconds(logged.run.totalTime);
  try {
    snapshotAt(dir.path().string(), end + 1);
    FAIL() << "no error past the end";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("past the end of the run"), std::string::npos);
  }
  EXPECT_THROW(snapshotAt(dir.path().string(), -1.0), Error);
  EXPECT_THROW(snapshotAt((dir.path() / "nothing").string()), Error);
  fs::create_directories(dir.path() / "empty");
  EXPECT_THROW(snapshotAt((dir.path() / "empty").string()), Error);
}

TEST(RunSnapshotTest, RobotsAreTheirNewestStateLogged) {
  ScratchDir dir("view");
  const auto state = [](SimTime t, const char* name, RobotMode mode, Cell at, bool carrying) {
    RobotState s;
    s.utime = t;
    s.robot = name;
    s.mode = mode;
    s.position = at;
    s.carrying = carrying;
    return std::pair<SimTime, Message>{t, Message{s}};
  };
  const LoggedAssembly logged =
      logAssembly(dir.path(), "wall", 3,
                  {state(fromSeconds(1), "r1", RobotMode::kCarrying, {-2, 0, 0}, true),
                   state(fromSeconds(2), "r2", RobotMode::kToDepot, {-3, 1, 0}, false),
                   state(fromSeconds(5), "r1", RobotMode::kFailed, {-1, 0, 0}, true)});
  const RunSnapshot at3 = snapshotAt(dir.path().string(), 3.0);
  ASSERT_EQ(at3.robots.size(), 2u);
  EXPECT_EQ(at3.robots[0].robot, "r1");
  EXPECT_EQ(at3.robots[0].mode, RobotMode::kCarrying);
  EXPECT_EQ(at3.activeRobots(), 2u);
  const RunSnapshot at6 = snapshotAt(dir.path().string(), 6.0);
  EXPECT_EQ(at6.robots[0].mode, RobotMode::kFailed);
  EXPECT_EQ(at6.robots[0].position, (Cell{-1, 0, 0}));
  EXPECT_EQ(at6.activeRobots(), 1u);
}

// Faces of `cells` that touch neither another of them nor the ground from above.
std::size_t visibleFaces(const std::vector<Cell>& cells) {
  const std::set<Cell> set(cells.begin(), cells.end());
  std::size_t faces = 0;
  for (const Cell& c : cells) {
    for (const Cell& d :
         std::vector<Cell>{{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}}) {
      const Cell n{c.x + d.x, c.y + d.y, c.z + d.z};
      if (n.z >= 0 && set.count(n) == 0) ++faces;
    }
  }
  return faces;
}

std::size_t countNamed(const mrpt::opengl::COpenGLScene& scene, const std::string& name) {
  std::size_t n = 0;
  const auto main = scene.getViewport("main");
  for (const auto& object : *main) {
    n += object && object->getName() == name ? 1 : 0;
  }
  return n;
}

TEST(SceneTest, OneMeshOfTheVisibleFacesGhostsAndSites) {
  ScratchDir dir("view");
  const LoggedAssembly logged = logAssembly(dir.path(), "wall", 3);
  const RunSnapshot snap = snapshotAt(dir.path().string(), toSeconds(logged.run.placements[15].t));
  ASSERT_EQ(snap.built.size(), 16u);
  ViewConfig view;
  const auto scene = buildScene(snap, view);
  const auto cubes = scene->getByName("cubes");
  ASSERT_TRUE(cubes);
  std::vector<Cell> built;
  for (const auto& b : snap.built) built.push_back(b.cell);
  EXPECT_EQ(std::dynamic_pointer_cast<mrpt::opengl::CSetOfTriangles>(cubes)->getTrianglesCount(),
            2 * visibleFaces(built));
  const auto sites =
      std::dynamic_pointer_cast<mrpt::opengl::CSetOfTriangles>(scene->getByName("sites"));
  ASSERT_TRUE(sites);
  EXPECT_EQ(sites->getTrianglesCount(), 12 * snap.sites.size());
  EXPECT_GT(snap.sites.size(), 0u);
  EXPECT_EQ(countNamed(*scene, "ghosts"), 1u);
  view.ghost = false;
  EXPECT_EQ(countNamed(*buildScene(snap, view), "ghosts"), 0u);
  // Colours run with placement time.
  EXPECT_EQ(placementColour(0, 100), mrpt::img::colormap(mrpt::img::cmJET, 0.0f));
  EXPECT_EQ(placementColour(100, 100), mrpt::img::colormap(mrpt::img::cmJET, 1.0f));
  EXPECT_NE(placementColour(20, 100), placementColour(80, 100));
}

// Pixels within `tolerance` of `colour` (each channel), left of the colour bar.
int pixelsNear(const mrpt::img::CImage& image, mrpt::img::TColor colour, int tolerance) {
  int n = 0;
  for (int y = 0; y < static_cast<int>(image.getHeight()); ++y) {
    for (int x = 0; x < static_cast<int>(image.getWidth() * 3 / 4); ++x) {
      const uint8_t* p = image.ptr<uint8_t>(x, y);  // BGR
      if (std::abs(p[2] - colour.R) <= tolerance && std::abs(p[1] - colour.G) <= tolerance &&
          std::abs(p[0] - colour.B) <= tolerance) {
        ++n;
      }
    }
  }
  return n;
}

TEST(PictureTest, RendersOffscreenAtTheSizeAskedWithTheSitesShown) {
  ScratchDir dir("view");
  const LoggedAssembly logged = logAssembly(dir.path(), "wall", 3);
  ViewConfig view;
  view.size = "320x200";
  const RunSnapshot mid = snapshotAt(dir.path().string(), toSeconds(logged.run.placements[15].t));
  const mrpt::img::CImage picture = renderPicture(*buildScene(mid, view), mid, view);
  EXPECT_EQ(picture.getWidth(), 320u);
  EXPECT_EQ(picture.getHeight(), 200u);
  // The promoted sites are the magenta boxes; at the end there are none.
  const mrpt::img::TColor magenta(255, 0, 200);
  EXPECT_GT(pixelsNear(picture, magenta, 90), 20);
  const RunSnapshot end = snapshotAt(dir.path().string());
  const mrpt::img::CImage last = renderPicture(*buildScene(end, view), end, view);
  EXPECT_EQ(pixelsNear(last, magenta, 90), 0);
  // The last cubes are red (late in the colour map); halfway through there are none yet.
  const mrpt::img::TColor late = placementColour(1, 1);
  EXPECT_GT(pixelsNear(last, late, 40), 50);
  EXPECT_EQ(pixelsNear(picture, late, 40), 0);
}

// A tiny known scene, drawn from above: cube A built at the end of the run, cell B a ghost.
RunSnapshot tinyScene(bool built) {
  RunSnapshot snap;
  snap.command = "test";
  snap.shape = "tiny";
  snap.at = snap.end = fromSeconds(10);
  snap.target = {{0, 0, 0}, {6, 0, 0}};
  if (built) snap.built.push_back({{0, 0, 0}, fromSeconds(10), false});
  return snap;
}

// The pixels where two pictures differ, away from the caption, the clock and the colour bar.
std::vector<std::pair<int, int>> differing(const mrpt::img::CImage& a, const mrpt::img::CImage& b) {
  std::vector<std::pair<int, int>> out;
  const int w = static_cast<int>(a.getWidth()), h = static_cast<int>(a.getHeight());
  for (int y = h / 8; y < h * 7 / 8; ++y) {
    for (int x = 0; x < w * 3 / 4; ++x) {
      const uint8_t* p = a.ptr<uint8_t>(x, y);
      const uint8_t* q = b.ptr<uint8_t>(x, y);
      if (std::abs(p[0] - q[0]) + std::abs(p[1] - q[1]) + std::abs(p[2] - q[2]) > 12) {
        out.emplace_back(x, y);
      }
    }
  }
  return out;
}

double meanLuminance(const mrpt::img::CImage& image, const std::vector<std::pair<int, int>>& at) {
  double sum = 0;
  for (const auto& [x, y] : at) {
    const uint8_t* p = image.ptr<uint8_t>(x, y);  // BGR
    sum += 0.0722 * p[0] + 0.7152 * p[1] + 0.2126 * p[2];
  }
  return at.empty() ? 0 : sum / static_cast<double>(at.size());
}

TEST(PictureTest, ATinyKnownSceneShowsTheCubeAndALighterGhostWhereTheyAre) {
  ViewConfig view;
  view.size = "320x240";
  view.view = ViewPreset::kTop;
  const auto draw = [&view](const RunSnapshot& snap, bool ghost) {
    ViewConfig v = view;
    v.ghost = ghost;
    return renderPicture(*buildScene(snap, v), snap, v);
  };
  const mrpt::img::CImage withGhost = draw(tinyScene(true), true);
  const mrpt::img::CImage cubeOnly = draw(tinyScene(true), false);
  const mrpt::img::CImage ground = draw(tinyScene(false), false);
  const std::vector<std::pair<int, int>> cube = differing(cubeOnly, ground);
  const std::vector<std::pair<int, int>> ghost = differing(withGhost, cubeOnly);
  ASSERT_GT(cube.size(), 100u);
  ASSERT_GT(ghost.size(), 100u);
  // Two separate blobs, six cells apart along x: every ghost pixel is on one side of every
  // cube pixel.
  const auto [cubeLo, cubeHi] = std::minmax_element(
      cube.begin(), cube.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  const auto [ghostLo, ghostHi] = std::minmax_element(
      ghost.begin(), ghost.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  EXPECT_TRUE(ghostLo->first > cubeHi->first || ghostHi->first < cubeLo->first);
  // The ghost is lighter than the built cube (dark red, the end of the colour map).
  EXPECT_GT(meanLuminance(withGhost, ghost), meanLuminance(cubeOnly, cube) + 40);
  // The same input gives the same picture.
  const mrpt::img::CImage again = draw(tinyScene(true), true);
  EXPECT_TRUE(differing(withGhost, again).empty());
}

// MRPT reaches the program only through the renderer plugin (world/view/renderer.hpp): a
// plugin that cannot be loaded, or a library that is not one, is one clear error naming it,
// and the commands that draw nothing run without it.
TEST(RenderPluginTest, APluginThatCannotBeLoadedIsOneClearErrorAndOnlyDrawingNeedsIt) {
  ScratchDir dir("plugin");
  const fs::path run = dir.path() / "run";
  const std::string missing = (dir.path() / "nowhere.so").string();
  const std::vector<std::pair<std::string, std::string>> plugins{
      {missing, "the renderer plugin " + missing + ": "},
      {"libm.so.6", "the renderer plugin libm.so.6: no swarmbuild_renderer in it"}};
  for (const auto& [plugin, message] : plugins) {
    ASSERT_EQ(setenv("SWARMBUILD_RENDER_PLUGIN", plugin.c_str(), 1), 0);
    const support::ProgramResult made = support::runProgram(
        "assemble --shape wall --seed 2 -q --force --out " + run.string(), dir.path());
    const support::ProgramResult drawn =
        support::runProgram("render " + run.string() + " --size 64x48", dir.path());
    unsetenv("SWARMBUILD_RENDER_PLUGIN");
    EXPECT_EQ(made.code, 0) << made.err;
    EXPECT_EQ(drawn.code, 2) << plugin;
    EXPECT_EQ(drawn.err.rfind("swarmbuild: error: " + message, 0), 0u) << drawn.err;
    EXPECT_EQ(std::count(drawn.err.begin(), drawn.err.end(), '\n'), 1) << drawn.err;
  }
  const support::ProgramResult drawn =
      support::runProgram("render " + run.string() + " --size 64x48", dir.path());
  EXPECT_EQ(drawn.code, 0) << drawn.err;
}

TEST(RenderCommandTest, WritesThePictureAndTheSceneAndRefusesBadInput) {
  ScratchDir dir("view");
  const fs::path run = dir.path() / "run";
  const support::ProgramResult made =
      support::runProgram("assemble --shape wall --seed 2 -q --out " + run.string(), dir.path());
  ASSERT_EQ(made.code, 0) << made.err;
  const support::ProgramResult r =
      support::runProgram("render " + run.string() + " --at 20 --size 400x300 --view top --scene " +
                              (dir.path() / "moment.3Dscene").string(),
                          dir.path());
  ASSERT_EQ(r.code, 0) << r.err;
  mrpt::img::CImage image;
  ASSERT_TRUE(image.loadFromFile((run / "render.png").string()));
  EXPECT_EQ(image.getWidth(), 400u);
  EXPECT_EQ(image.getHeight(), 300u);
  mrpt::opengl::COpenGLScene scene;
  ASSERT_TRUE(scene.loadFromFile((dir.path() / "moment.3Dscene").string()));
  EXPECT_TRUE(scene.getByName("cubes"));
  EXPECT_NE(r.out.find("swarmbuild render"), std::string::npos);

  const std::vector<std::pair<std::string, std::string>> bad{
      {"--at 100000", "past the end of the run"},
      {"--size 12x12", "--size 12x12: expected WIDTHxHEIGHT"},
      {"--size wide", "--size wide"},
      {"--view under", "--view under: expected iso, top, front or side"},
      {"--camera 10,20", "--camera 10,20: expected AZIMUTH,ELEVATION,DISTANCE"},
      {"--camera 10,95,30", "the elevation is from -90 to 90"},
      {"--ghost maybe", "--ghost maybe: expected on or off"},
      {"--out picture.jpg", "--out picture.jpg: expected a .png file"},
  };
  for (const auto& [flags, message] : bad) {
    const support::ProgramResult e =
        support::runProgram("render " + run.string() + " " + flags, dir.path());
    EXPECT_EQ(e.code, 2) << flags;
    EXPECT_NE(e.err.find(message), std::string::npos) << flags << ": " << e.err;
  }
  const support::ProgramResult missing =
      support::runProgram("render " + (dir.path() / "nowhere").string(), dir.path());
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("no such file"), std::string::npos) << missing.err;
}

// Frames of the video's first stream, as ffprobe counts them by decoding (-1 if unreadable).
int framesIn(const fs::path& video, const fs::path& scratch) {
  const fs::path out = scratch / "ffprobe.txt";
  const std::string command =
      "ffprobe -v error -count_frames -select_streams v:0 -show_entries "
      "stream=nb_read_frames -of csv=p=0 '" +
      video.string() + "' >'" + out.string() + "' 2>&1";
  if (std::system(command.c_str()) != 0) return -1;  // NOLINT(cert-env33-c)
  try {
    return std::stoi(support::slurp(out));
  } catch (const std::exception&) {
    return -1;
  }
}

TEST(AnimateCommandTest, WritesVideosThatFfprobeReadsWithTheFramesAsked) {
  ScratchDir dir("view");
  const fs::path run = dir.path() / "run";
  ASSERT_EQ(
      support::runProgram("assemble --shape wall --seed 2 -q --out " + run.string(), dir.path())
          .code,
      0);
  const fs::path mp4 = dir.path() / "wall.mp4", gif = dir.path() / "wall.gif";
  const support::ProgramResult a =
      support::runProgram("animate " + run.string() + " --out " + mp4.string() +
                              " --fps 4 --duration 2 --size 160x120 --orbit -q",
                          dir.path());
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_EQ(framesIn(mp4, dir.path()), 8);
  EXPECT_NE(a.out.find("8 frames of 160x120"), std::string::npos) << a.out;
  const support::ProgramResult b =
      support::runProgram("animate " + run.string() + " --out " + gif.string() +
                              " --fps 3 --duration 1 --size 96x64 -q",
                          dir.path());
  ASSERT_EQ(b.code, 0) << b.err;
  EXPECT_EQ(framesIn(gif, dir.path()), 3);

  const std::vector<std::pair<std::string, std::string>> bad{
      {"--out v.mp4 --fps 0", "--fps 0: expected 1 to 120"},
      {"--out v.mp4 --duration 0", "--duration 0: expected seconds of video"},
      {"--out v.avi", "--out v.avi: expected an .mp4 or a .gif file"},
      {"--out v.mp4 --size 161x120", "needs an even width and height"},
      {"--out v.gif --view under", "--view under"},
  };
  for (const auto& [flags, message] : bad) {
    const support::ProgramResult e =
        support::runProgram("animate " + run.string() + " -q " + flags, dir.path());
    EXPECT_EQ(e.code, 2) << flags;
    EXPECT_NE(e.err.find(message), std::string::npos) << flags << ": " << e.err;
  }
}

// A swarm's robots at the middle of its run, from the routes in its log: on the lattice, one
// to a cell, drawn in their mode's colours over what the picture shows without them; the depots
// where they started.
TEST(PictureTest, ASwarmRunShowsItsRobotsAtTheirLoggedPositions) {
  ScratchDir dir("view");
  const fs::path run = dir.path() / "swarm";
  ASSERT_EQ(support::runProgram("swarm --shape wall --robots 20 --seed 2 -q --out " + run.string(),
                                dir.path())
                .code,
            0);
  const RunLog log(run.string());
  const RunSnapshot mid = log.at(toSeconds(log.end()) / 2);
  EXPECT_GE(mid.depots.size(), 4u);
  std::set<Cell> cells;
  int onTheLattice = 0;
  for (const RobotState& r : mid.robots) {
    if (!onLattice(r.mode)) continue;
    ++onTheLattice;
    EXPECT_TRUE(cells.insert(r.position).second) << "two robots in one cell";
  }
  EXPECT_EQ(mid.robots.size(), 20u);
  ASSERT_GT(onTheLattice, 0);
  ViewConfig view;
  view.size = "480x320";
  view.view = ViewPreset::kTop;
  const mrpt::img::CImage with = renderPicture(*buildScene(mid, view), mid, view);
  RunSnapshot without = mid;
  without.robots.clear();
  const mrpt::img::CImage bare = renderPicture(*buildScene(without, view), without, view);
  const auto robotPixels = differing(with, bare);
  EXPECT_GT(robotPixels.size(), 10u * static_cast<std::size_t>(onTheLattice));
  int coloured = 0;
  for (const RobotState& r : mid.robots) {
    if (onLattice(r.mode)) coloured += pixelsNear(with, robotColour(r.mode), 90);
  }
  EXPECT_GT(coloured, 20);
}

}  // namespace
}  // namespace swarmbuild
