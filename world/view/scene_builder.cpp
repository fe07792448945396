#include "world/view/scene_builder.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>
#include <mrpt/img/color_maps.h>
#include <mrpt/opengl/CFBORender.h>
#include <mrpt/opengl/CGridPlaneXY.h>
#include <mrpt/opengl/COpenGLViewport.h>
#include <mrpt/opengl/CSetOfTriangles.h>

#include <algorithm>
#include <charconv>
#include <cmath>
#include <set>
#include <unordered_set>
#include <vector>

namespace swarmbuild {

namespace {

using mrpt::img::TColor;
using mrpt::math::TPoint3Df;

struct CellHash {
  std::size_t operator()(const Cell& c) const {
    return std::hash<int64_t>()((static_cast<int64_t>(c.x) * 73856093) ^
                                (static_cast<int64_t>(c.y) * 19349663) ^
                                (static_cast<int64_t>(c.z) * 83492791));
  }
};
using CellSet = std::unordered_set<Cell, CellHash>;

// The four corners of face `d` of the unit cube at `c`, counter-clockwise seen from outside.
std::array<TPoint3Df, 4> faceCorners(const Cell& c, int d) {
  const auto x = static_cast<float>(c.x), y = static_cast<float>(c.y), z = static_cast<float>(c.z);
  const float X = x + 1, Y = y + 1, Z = z + 1;
  switch (d) {
    case 0:  // +x
      return {TPoint3Df{X, y, z}, {X, Y, z}, {X, Y, Z}, {X, y, Z}};
    case 1:  // -x
      return {TPoint3Df{x, y, z}, {x, y, Z}, {x, Y, Z}, {x, Y, z}};
    case 2:  // +y
      return {TPoint3Df{x, Y, z}, {x, Y, Z}, {X, Y, Z}, {X, Y, z}};
    case 3:  // -y
      return {TPoint3Df{x, y, z}, {X, y, z}, {X, y, Z}, {x, y, Z}};
    case 4:  // +z
      return {TPoint3Df{x, y, Z}, {X, y, Z}, {X, Y, Z}, {x, Y, Z}};
    default:  // -z
      return {TPoint3Df{x, y, z}, {x, Y, z}, {X, Y, z}, {X, y, z}};
  }
}

constexpr std::array<Cell, 6> kFaces{Cell{1, 0, 0},  Cell{-1, 0, 0}, Cell{0, 1, 0},
                                     Cell{0, -1, 0}, Cell{0, 0, 1},  Cell{0, 0, -1}};

// Adds the two triangles of each face of `c` that `visible` says is seen.
template <class Visible>
void addFaces(mrpt::opengl::CSetOfTriangles& mesh, const Cell& c, TColor colour,
              const Visible& visible) {
  for (int d = 0; d < 6; ++d) {
    const Cell n{c.x + kFaces[d].x, c.y + kFaces[d].y, c.z + kFaces[d].z};
    if (n.z < 0 || !visible(n)) continue;  // the ground hides bottom faces at z = 0
    const std::array<TPoint3Df, 4> p = faceCorners(c, d);
    for (const auto& tri : {std::array<int, 3>{0, 1, 2}, std::array<int, 3>{0, 2, 3}}) {
      mrpt::opengl::TTriangle t(p[tri[0]], p[tri[1]], p[tri[2]]);
      t.setColor(colour);
      mesh.insertTriangle(t);
    }
  }
}

// Adds the twelve triangles of the box [lo, hi] (MRPT's CBox and CSphere hold Eigen members
// that their own Create() does not align, which UBSan reports; a mesh has none).
void addBox(mrpt::opengl::CSetOfTriangles& mesh, const TPoint3Df& lo, const TPoint3Df& hi,
            TColor colour) {
  const std::array<TPoint3Df, 8> v{
      TPoint3Df{lo.x, lo.y, lo.z}, {hi.x, lo.y, lo.z}, {hi.x, hi.y, lo.z}, {lo.x, hi.y, lo.z},
      {lo.x, lo.y, hi.z},          {hi.x, lo.y, hi.z}, {hi.x, hi.y, hi.z}, {lo.x, hi.y, hi.z}};
  static constexpr std::array<std::array<int, 4>, 6> kQuads{
      {{0, 3, 2, 1}, {4, 5, 6, 7}, {0, 1, 5, 4}, {2, 3, 7, 6}, {1, 2, 6, 5}, {0, 4, 7, 3}}};
  for (const auto& q : kQuads) {
    for (const auto& tri :
         {std::array<int, 3>{q[0], q[1], q[2]}, std::array<int, 3>{q[0], q[2], q[3]}}) {
      mrpt::opengl::TTriangle t(v[tri[0]], v[tri[1]], v[tri[2]]);
      t.setColor(colour);
      mesh.insertTriangle(t);
    }
  }
}

struct Bounds {
  Cell lo{0, 0, 0}, hi{0, 0, 0};
  void add(const Cell& c) {
    lo = {std::min(lo.x, c.x), std::min(lo.y, c.y), std::min(lo.z, c.z)};
    hi = {std::max(hi.x, c.x), std::max(hi.y, c.y), std::max(hi.z, c.z)};
  }
};

// Azimuth, elevation and distance of the camera for a view of `bounds`.
std::array<float, 3> cameraFor(const ViewConfig& view, const Bounds& b) {
  const float dx = static_cast<float>(b.hi.x - b.lo.x + 1),
              dy = static_cast<float>(b.hi.y - b.lo.y + 1),
              dz = static_cast<float>(b.hi.z - b.lo.z + 1);
  const float diagonal = std::sqrt(dx * dx + dy * dy + dz * dz);
  const float distance = std::max(6.0f, 2.1f * diagonal);
  if (!view.camera.empty()) {
    std::array<float, 3> v{};
    std::size_t i = 0, start = 0;
    const std::string& s = view.camera;
    for (std::size_t k = 0; k <= s.size() && i < 3; ++k) {
      if (k == s.size() || s[k] == ',') {
        v[i++] = std::stof(s.substr(start, k - start));
        start = k + 1;
      }
    }
    return v;
  }
  switch (view.view) {
    case ViewPreset::kTop:
      return {-90, 90, distance};
    case ViewPreset::kFront:
      return {-90, 0, distance};
    case ViewPreset::kSide:
      return {0, 0, distance};
    case ViewPreset::kIso:
    default:
      return {-50, 30, distance};
  }
}

}  // namespace

TColor placementColour(SimTime t, SimTime end) {
  const float f = end > 0 ? static_cast<float>(std::clamp(
                                static_cast<double>(t) / static_cast<double>(end), 0.0, 1.0))
                          : 1.0f;
  return mrpt::img::colormap(mrpt::img::cmJET, f);
}

TColor robotColour(RobotMode mode) {
  switch (mode) {
    case RobotMode::kIdle:
      return {160, 160, 160};
    case RobotMode::kToDepot:
      return {60, 120, 255};
    case RobotMode::kCarrying:
      return {255, 170, 0};
    case RobotMode::kDepositing:
      return {0, 220, 90};
    case RobotMode::kFailed:
      return {200, 0, 0};
    case RobotMode::kPickingUp:
      return {150, 150, 150};
    case RobotMode::kBackingOff:
      return {140, 80, 200};
    case RobotMode::kWaiting:
      return {120, 120, 160};
    case RobotMode::kGone:
    case RobotMode::kReplaced:
      return {90, 0, 0};
  }
  return {255, 255, 255};
}

mrpt::opengl::COpenGLScene::Ptr buildScene(const RunSnapshot& snap, const ViewConfig& view) {
  view.validate();
  auto scene = mrpt::opengl::COpenGLScene::Create();
  Bounds bounds;
  bool any = false;
  const auto include = [&](const Cell& c) {
    if (!any) bounds.lo = bounds.hi = c;
    any = true;
    bounds.add(c);
  };
  for (const Cell& c : snap.target) include(c);
  for (const RunSnapshot::Built& b : snap.built) include(b.cell);
  for (const RobotState& r : snap.robots) {
    if (onLattice(r.mode)) include(r.position);
  }
  for (const Cell& d : snap.depots) include(d);

  // The ground and its grid, a margin round the structure.
  const float margin = 3;
  const float x0 = static_cast<float>(bounds.lo.x) - margin,
              x1 = static_cast<float>(bounds.hi.x) + 1 + margin;
  const float y0 = static_cast<float>(bounds.lo.y) - margin,
              y1 = static_cast<float>(bounds.hi.y) + 1 + margin;
  auto ground = mrpt::opengl::CSetOfTriangles::Create();
  {
    mrpt::opengl::TTriangle a(TPoint3Df{x0, y0, -0.01f}, {x1, y0, -0.01f}, {x1, y1, -0.01f});
    mrpt::opengl::TTriangle b(TPoint3Df{x0, y0, -0.01f}, {x1, y1, -0.01f}, {x0, y1, -0.01f});
    a.setColor(TColor(225, 222, 214));
    b.setColor(TColor(225, 222, 214));
    ground->insertTriangle(a);
    ground->insertTriangle(b);
  }
  ground->setName("ground");
  scene->insert(ground);
  auto grid = mrpt::opengl::CGridPlaneXY::Create(x0, x1, y0, y1, 0.0f, 1.0f, 1.0f);
  grid->setColor_u8(TColor(150, 150, 150));
  grid->setName("grid");
  scene->insert(grid);

  // Built cubes: one mesh of the faces not hidden by another built cube.
  CellSet built;
  for (const RunSnapshot::Built& b : snap.built) built.insert(b.cell);
  auto cubes = mrpt::opengl::CSetOfTriangles::Create();
  cubes->reserve(snap.built.size() * 4);
  for (const RunSnapshot::Built& b : snap.built) {
    const TColor colour = b.initial ? TColor(120, 120, 120) : placementColour(b.t, snap.end);
    addFaces(*cubes, b.cell, colour, [&built](const Cell& n) { return built.count(n) == 0; });
  }
  cubes->setName("cubes");
  scene->insert(cubes);

  // Ghosts: the missing cells' faces that border neither a built cube nor another ghost.
  if (view.ghost) {
    CellSet missing;
    for (const Cell& c : snap.target) {
      if (built.count(c) == 0) missing.insert(c);
    }
    auto ghosts = mrpt::opengl::CSetOfTriangles::Create();
    for (const Cell& c : snap.target) {
      if (missing.count(c) == 0) continue;
      addFaces(*ghosts, c, TColor(90, 130, 200, 30),
               [&](const Cell& n) { return missing.count(n) == 0 && built.count(n) == 0; });
    }
    ghosts->setName("ghosts");
    scene->insert(ghosts);
  }

  // Promoted sites: a bright box in each cell, one mesh.
  auto sites = mrpt::opengl::CSetOfTriangles::Create();
  for (const Cell& c : snap.sites) {
    const auto x = static_cast<float>(c.x), y = static_cast<float>(c.y),
               z = static_cast<float>(c.z);
    addBox(*sites, {x + 0.05f, y + 0.05f, z + 0.05f}, {x + 0.95f, y + 0.95f, z + 0.95f},
           TColor(255, 0, 200, 170));
  }
  sites->setName("sites");
  scene->insert(sites);

  // Depots: a dark pad on the ground of each depot's cell.
  auto depots = mrpt::opengl::CSetOfTriangles::Create();
  for (const Cell& c : snap.depots) {
    const auto x = static_cast<float>(c.x), y = static_cast<float>(c.y),
               z = static_cast<float>(c.z);
    addBox(*depots, {x + 0.05f, y + 0.05f, z}, {x + 0.95f, y + 0.95f, z + 0.06f},
           TColor(40, 90, 90));
  }
  depots->setName("depots");
  scene->insert(depots);

  // Robots on the lattice: a body in the cell they stand in, coloured by mode; a cube on top
  // when carrying. Those in a depot, gone or replaced are not drawn.
  auto robots = mrpt::opengl::CSetOfTriangles::Create();
  for (const RobotState& r : snap.robots) {
    if (!onLattice(r.mode)) continue;
    const float x = static_cast<float>(r.position.x) + 0.5f,
                y = static_cast<float>(r.position.y) + 0.5f, z = static_cast<float>(r.position.z);
    addBox(*robots, {x - 0.3f, y - 0.3f, z}, {x + 0.3f, y + 0.3f, z + 0.5f}, robotColour(r.mode));
    if (r.carrying) {
      addBox(*robots, {x - 0.2f, y - 0.2f, z + 0.5f}, {x + 0.2f, y + 0.2f, z + 0.9f},
             TColor(230, 230, 230));
    }
  }
  robots->setName("robots");
  scene->insert(robots);

  // The camera, on the main viewport (what SceneViewer3D opens with, and what renders).
  mrpt::opengl::COpenGLViewport::Ptr main = scene->getViewport("main");
  main->setCustomBackgroundColor(mrpt::img::TColorf(0.97f, 0.97f, 0.98f));
  const std::array<float, 3> cam = cameraFor(view, bounds);
  mrpt::opengl::CCamera& camera = main->getCamera();
  camera.setPointingAt((x0 + x1) / 2, (y0 + y1) / 2,
                       static_cast<float>(bounds.hi.z + 1 - bounds.lo.z) / 2);
  camera.setAzimuthDegrees(cam[0]);
  camera.setElevationDegrees(cam[1]);
  camera.setZoomDistance(cam[2]);
  // Clip planes close round the scene: the depth buffer's precision is spent where it is.
  const float radius = 0.5f * std::sqrt((x1 - x0) * (x1 - x0) + (y1 - y0) * (y1 - y0) +
                                        static_cast<float>((bounds.hi.z + 2 - bounds.lo.z) *
                                                           (bounds.hi.z + 2 - bounds.lo.z)));
  main->setViewportClipDistances(std::max(0.1f, cam[2] - 1.2f * radius), cam[2] + 1.2f * radius);

  // Light from behind the camera's shoulder, so that the faces seen are lit.
  mrpt::opengl::TLightParameters& light = main->lightParameters();
  const double az = cam[0] * M_PI / 180 + 0.5, el = std::max(cam[1], 20.0f) * M_PI / 180 + 0.3;
  light.direction = mrpt::math::TVector3Df(static_cast<float>(-std::cos(el) * std::cos(az)),
                                           static_cast<float>(-std::cos(el) * std::sin(az)),
                                           static_cast<float>(-std::sin(el)));
  light.ambient = mrpt::img::TColorf(0.45f, 0.45f, 0.45f);
  light.diffuse = mrpt::img::TColorf(0.65f, 0.65f, 0.65f);

  return scene;
}

std::string caption(const RunSnapshot& snap) {
  return fmt::format("{} | {} | t = {:.1f} s | {} of {} cubes built | {} robots active", snap.shape,
                     snap.command, toSeconds(snap.at), snap.built.size(), snap.targetCubes(),
                     snap.activeRobots());
}

PictureRenderer::PictureRenderer(const ViewConfig& view)
    : size_(view.pixels()),
      fbo_(std::make_unique<mrpt::opengl::CFBORender>(static_cast<unsigned>(size_[0]),
                                                      static_cast<unsigned>(size_[1]))) {}

PictureRenderer::~PictureRenderer() = default;

mrpt::img::CImage renderPicture(const mrpt::opengl::COpenGLScene& scene, const RunSnapshot& snap,
                                const ViewConfig& view) {
  PictureRenderer renderer(view);
  return renderer.render(scene, snap);
}

mrpt::img::CImage PictureRenderer::render(const mrpt::opengl::COpenGLScene& scene,
                                          const RunSnapshot& snap) {
  fbo_->getCamera(scene) = scene.getViewport("main")->getCamera();
  mrpt::img::CImage image;
  fbo_->render_RGB(scene, image);

  // The caption along the bottom, and the colour bar of placement times on the right.
  const int w = size_[0], h = size_[1];
  const TColor ink(25, 25, 25);
  const bool large = w >= 1000 && h >= 600;
  image.selectTextFont(large ? "10x20" : "6x13");
  const int line = large ? 24 : 15;
  image.textOut(10, h - line - 6, caption(snap), ink);
  image.textOut(10, 8,
                fmt::format("t = {:.1f} s of {:.1f} s", toSeconds(snap.at), toSeconds(snap.end)),
                ink);  // the clock
  const int barW = std::max(8, w / 60), barH = h / 2;
  const int bx = w - barW - std::max(60, w / 14), by = (h - barH) / 2;
  for (int i = 0; i < barH; ++i) {
    const double f = 1.0 - static_cast<double>(i) / (barH - 1);
    image.line(bx, by + i, bx + barW, by + i,
               placementColour(static_cast<SimTime>(f * 1e6), static_cast<SimTime>(1e6)));
  }
  image.rectangle(bx, by, bx + barW, by + barH - 1, ink);
  const int tx = bx + barW + 6;
  image.textOut(bx - 20, by - line - 4, "placed at", ink);
  image.textOut(tx, by - line / 2, fmt::format("{:.0f} s", toSeconds(snap.end)), ink);
  image.textOut(tx, by + barH / 2 - line / 2, fmt::format("{:.0f} s", toSeconds(snap.end) / 2),
                ink);
  image.textOut(tx, by + barH - line / 2, "0 s", ink);
  return image;
}

}  // namespace swarmbuild
