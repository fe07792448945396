#include "world/tank/tank.hpp"

#include "maps/error.hpp"

#include <box2d/box2d.h>
#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <numbers>

namespace swarmbuild::tank {

namespace {

// Box2D's iterations per step (its manual's recommendation for games, ample for a few bodies).
constexpr int kVelocityIterations = 8;
constexpr int kPositionIterations = 3;
// Half the side of a module and of a cube, cm.
constexpr double kHalfSide = 0.5;
// Radius of the circle round a unit square: two squares closer than twice this may overlap.
constexpr double kCircumradius = 0.7072;
// Where modules enter: this far in from the left wall, at mid-height (cm).
constexpr double kInletInset = 0.75;
// The jet's swirl has its core radius at this fraction of the smaller tank side.
constexpr double kSwirlCoreFraction = 0.35;
// Tries of a random free place before scatterModules() gives up.
constexpr int kPlacementTries = 100000;
// The most flow grid points a tank may have (the sparse factorisation's memory and time).
constexpr double kMaxFlowPoints = 1e6;

// Checks the config first: everything after it depends on its ranges.
TankBounds boundsOf(const WorkArea& area, const TankConfig& config) {
  config.validate();
  const int margin = config.margin;
  const TankBounds b{
      static_cast<double>(area.lo.x - margin), static_cast<double>(area.lo.y - margin),
      static_cast<double>(area.hi.x + 1 + margin), static_cast<double>(area.hi.y + 1 + margin)};
  const double points = b.width() * b.height() * config.flowResolution * config.flowResolution;
  if (points > kMaxFlowPoints) {
    throw Error(fmt::format(
        "--flow-resolution {} in a {:g} x {:g} cm tank: {:g} flow grid points (expected at most "
        "{:g}: a smaller --margin or --flow-resolution)",
        config.flowResolution, b.width(), b.height(), points, kMaxFlowPoints));
  }
  return b;
}

Vec2 centreOf(const Cell& c) { return {c.x + kHalfSide, c.y + kHalfSide}; }

}  // namespace

struct Tank::Module {
  int id = 0;
  b2Body* body = nullptr;
  Vec2 accel = Vec2::Zero();  ///< The OU agitation, cm/s².
  double spinAccel = 0;       ///< rad/s².
};

struct Tank::Physics {
  b2World world{b2Vec2(0, 0)};  // top-down: no gravity
  b2Body* walls = nullptr;
  std::vector<std::pair<Cell, b2Body*>> cubes;
};

Tank::Tank(const TankConfig& config, const WorkArea& area, uint64_t seed)
    : config_(config),
      bounds_(boundsOf(area, config)),
      inlet_(bounds_.xMin + kInletInset, bounds_.centre().y()),
      swirlCore_(kSwirlCoreFraction * std::min(bounds_.width(), bounds_.height())),
      flow_(bounds_, config.flowResolution),
      physics_(std::make_unique<Physics>()),
      agitationRng_(deriveSeed(seed, "tank-agitation")),
      placementRng_(deriveSeed(seed, "tank-placement")) {
  physics_->world.SetContinuousPhysics(config_.continuous);
  // The walls: four static boxes 1 cm thick just outside the floor.
  b2BodyDef def;
  physics_->walls = physics_->world.CreateBody(&def);
  const auto wall = [&](double cx, double cy, double hx, double hy) {
    b2PolygonShape box;
    box.SetAsBox(static_cast<float>(hx), static_cast<float>(hy),
                 b2Vec2(static_cast<float>(cx), static_cast<float>(cy)), 0);
    b2FixtureDef f;
    f.shape = &box;
    f.friction = static_cast<float>(config_.friction);
    f.restitution = static_cast<float>(config_.restitution);
    physics_->walls->CreateFixture(&f);
  };
  const Vec2 c = bounds_.centre();
  const double w = bounds_.width() / 2 + 1, h = bounds_.height() / 2 + 1;
  wall(bounds_.xMin - 0.5, c.y(), 0.5, h);
  wall(bounds_.xMax + 0.5, c.y(), 0.5, h);
  wall(c.x(), bounds_.yMin - 0.5, w, 0.5);
  wall(c.x(), bounds_.yMax + 0.5, w, 0.5);
}

Tank::~Tank() = default;

bool Tank::cellInside(const Cell& cell) const {
  return cell.z == 0 && cell.x >= bounds_.xMin && cell.x + 1 <= bounds_.xMax &&
         cell.y >= bounds_.yMin && cell.y + 1 <= bounds_.yMax;
}

void Tank::addCube(const Cell& cell) {
  SWARMBUILD_DEMAND(cellInside(cell),
                    fmt::format("cube ({}, {}, {}) outside the tank", cell.x, cell.y, cell.z));
  if (std::find(cubes_.begin(), cubes_.end(), cell) != cubes_.end()) return;
  cubes_.push_back(cell);
  std::erase(sinks_, cell);
  b2BodyDef def;
  def.position.Set(static_cast<float>(cell.x + kHalfSide), static_cast<float>(cell.y + kHalfSide));
  b2Body* body = physics_->world.CreateBody(&def);
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(kHalfSide), static_cast<float>(kHalfSide));
  b2FixtureDef f;
  f.shape = &box;
  f.friction = static_cast<float>(config_.friction);
  f.restitution = static_cast<float>(config_.restitution);
  body->CreateFixture(&f);
  physics_->cubes.emplace_back(cell, body);
  flowChanged();
}

void Tank::openSink(const Cell& cell) {
  if (!cellInside(cell)) {
    throw Error(
        fmt::format("sink at ({}, {}, {}): outside the tank's floor", cell.x, cell.y, cell.z));
  }
  if (std::find(cubes_.begin(), cubes_.end(), cell) != cubes_.end()) {
    throw Error(fmt::format("sink at ({}, {}, {}): the cell holds a cube", cell.x, cell.y, cell.z));
  }
  if (sinkOpen(cell)) return;
  sinks_.push_back(cell);
  flowChanged();
}

void Tank::closeSink(const Cell& cell) {
  if (!sinkOpen(cell)) return;
  std::erase(sinks_, cell);
  flowChanged();
}

void Tank::setSinks(const std::vector<Cell>& cells) {
  for (const Cell& cell : cells) {
    if (!cellInside(cell)) {
      throw Error(
          fmt::format("sink at ({}, {}, {}): outside the tank's floor", cell.x, cell.y, cell.z));
    }
    if (std::find(cubes_.begin(), cubes_.end(), cell) != cubes_.end()) {
      throw Error(
          fmt::format("sink at ({}, {}, {}): the cell holds a cube", cell.x, cell.y, cell.z));
    }
  }
  std::vector<Cell> sinks;
  for (const Cell& cell : cells) {
    if (std::find(sinks.begin(), sinks.end(), cell) == sinks.end()) sinks.push_back(cell);
  }
  if (sinks == sinks_) return;
  sinks_ = std::move(sinks);
  flowChanged();
}

bool Tank::sinkOpen(const Cell& cell) const {
  return std::find(sinks_.begin(), sinks_.end(), cell) != sinks_.end();
}

void Tank::flowChanged() { flowStale_ = true; }

void Tank::updateFlow() const {
  if (!flowStale_) return;
  flowStale_ = false;
  std::vector<Sink> sinks;
  sinks.reserve(sinks_.size());
  for (const Cell& c : sinks_) sinks.push_back({c, config_.sinkStrength});
  flow_.solve(cubes_, sinks);
}

const FlowField& Tank::flow() const {
  updateFlow();
  return flow_;
}

Vec2 Tank::fluidVelocity(const Vec2& p) const {
  updateFlow();
  Vec2 u = flow_.velocity(p);
  if (config_.circulation > 0) {
    // The jet's mean circulation: a Rankine vortex round the tank's centre (solid rotation
    // inside the core radius, speed falling as 1/r outside), counter-clockwise.
    const Vec2 r = p - bounds_.centre();
    const double d = r.norm();
    if (d > 0) {
      const double speed =
          config_.circulation * (d <= swirlCore_ ? d / swirlCore_ : swirlCore_ / d);
      u += speed * Vec2(-r.y(), r.x()) / d;
    }
  }
  return u;
}

double Tank::gaussian() {
  // Box-Muller with our own uniform draws, so that a seed gives the same numbers everywhere.
  const double u1 = agitationRng_.uniform01(), u2 = agitationRng_.uniform01();
  return std::sqrt(-2 * std::log1p(-u1)) * std::cos(2 * std::numbers::pi * u2);
}

void Tank::addModule(const Vec2& position, double angle) {
  b2BodyDef def;
  def.type = b2_dynamicBody;
  def.position.Set(static_cast<float>(position.x()), static_cast<float>(position.y()));
  def.angle = static_cast<float>(angle);
  def.linearDamping = static_cast<float>(1 / config_.dragTime);
  def.angularDamping = static_cast<float>(1 / config_.spinDragTime);
  b2Body* body = physics_->world.CreateBody(&def);
  b2PolygonShape box;
  box.SetAsBox(static_cast<float>(kHalfSide), static_cast<float>(kHalfSide));
  b2FixtureDef f;
  f.shape = &box;
  f.density = 1;  // g/cm²: a module of 1 cm² weighs 1 g
  f.friction = static_cast<float>(config_.friction);
  f.restitution = static_cast<float>(config_.restitution);
  body->CreateFixture(&f);
  Module m;
  m.id = nextId_++;
  m.body = body;
  // The agitation starts in its stationary distribution.
  m.accel = config_.agitation * Vec2(gaussian(), gaussian());
  m.spinAccel = config_.spinAgitation * gaussian();
  modules_.push_back(m);
}

void Tank::scatterModules() {
  const auto freeAt = [&](const Vec2& p) {
    for (const Cell& c : cubes_) {
      if ((p - centreOf(c)).norm() < 2 * kCircumradius) return false;
    }
    for (const Cell& c : sinks_) {
      if ((p - centreOf(c)).norm() < 2 * kCircumradius) return false;
    }
    for (const Module& m : modules_) {
      const b2Vec2 q = m.body->GetPosition();
      if ((p - Vec2(q.x, q.y)).norm() < 2 * kCircumradius) return false;
    }
    return true;
  };
  const double lo = kCircumradius;
  int tries = 0;
  while (static_cast<int>(modules_.size()) < config_.modules) {
    const Vec2 p(bounds_.xMin + lo + placementRng_.uniform01() * (bounds_.width() - 2 * lo),
                 bounds_.yMin + lo + placementRng_.uniform01() * (bounds_.height() - 2 * lo));
    const double angle = placementRng_.uniform01() * std::numbers::pi / 2;
    if (freeAt(p)) {
      addModule(p, angle);
    } else if (++tries > kPlacementTries) {
      throw Error(fmt::format(
          "--modules {}: no room for that many modules in a {:g} x {:g} cm tank (expected "
          "fewer modules or a larger --margin)",
          config_.modules, bounds_.width(), bounds_.height()));
    }
  }
}

SimTime Tank::now() const { return fromSeconds(nowSeconds()); }

double Tank::nowSeconds() const {
  return static_cast<double>(substeps_) / (config_.stepRate * config_.substeps);
}

std::vector<CaptureEvent> Tank::step() {
  std::vector<CaptureEvent> captures;
  for (int s = 0; s < config_.substeps; ++s) substep(captures, false);
  return captures;
}

void Tank::substep(std::vector<CaptureEvent>& captures, bool firstOnly) {
  const double dt = 1 / (config_.stepRate * config_.substeps);
  // Exact update of an Ornstein-Uhlenbeck process over dt: keeps its variance at any step.
  const double rho = std::exp(-dt / config_.agitationTime);
  const double kick = std::sqrt(1 - rho * rho);
  const double tolerance = config_.snapTolerance * std::numbers::pi / 180;
  for (Module& m : modules_) {
    m.accel = rho * m.accel + kick * config_.agitation * Vec2(gaussian(), gaussian());
    m.spinAccel = rho * m.spinAccel + kick * config_.spinAgitation * gaussian();
    const b2Vec2 q = m.body->GetPosition();
    const Vec2 u = fluidVelocity(Vec2(q.x, q.y));
    // Linear drag towards the fluid's velocity: Box2D's damping gives -m v / dragTime, this
    // force the + m u / dragTime; the agitation is an acceleration.
    const double mass = m.body->GetMass();
    const Vec2 force = mass * (u / config_.dragTime + m.accel);
    m.body->ApplyForceToCenter(b2Vec2(static_cast<float>(force.x()), static_cast<float>(force.y())),
                               true);
    m.body->ApplyTorque(static_cast<float>(m.body->GetInertia() * m.spinAccel), true);
  }
  physics_->world.Step(static_cast<float>(dt), kVelocityIterations, kPositionIterations);
  ++substeps_;
  if (sinks_.empty()) return;
  for (std::size_t i = 0; i < modules_.size();) {
    const b2Vec2 q = modules_[i].body->GetPosition();
    const Vec2 p(q.x, q.y);
    // Misalignment: the angle to the nearest quarter turn.
    const double a = modules_[i].body->GetAngle();
    const double quarter = std::numbers::pi / 2;
    const double off = std::abs(a - quarter * std::round(a / quarter));
    const auto sink = std::find_if(sinks_.begin(), sinks_.end(), [&](const Cell& c) {
      return (p - centreOf(c)).norm() <= config_.captureDistance;
    });
    if (sink == sinks_.end() || off > tolerance) {
      ++i;
      continue;
    }
    const Cell cell = *sink;
    captures.push_back({now(), cell, modules_[i].id});
    physics_->world.DestroyBody(modules_[i].body);
    modules_.erase(modules_.begin() + static_cast<std::ptrdiff_t>(i));
    addCube(cell);  // closes the sink and re-solves the flow
    // The paper's feed: a new module enters at the inlet, so that M stay free.
    addModule(inlet_, 0);
    if (firstOnly) return;
  }
}

std::vector<CaptureEvent> Tank::advanceUntil(SimTime until, bool stopAtCapture) {
  std::vector<CaptureEvent> captures;
  while (now() < until) {
    std::vector<CaptureEvent> c = step();
    captures.insert(captures.end(), c.begin(), c.end());
    if (stopAtCapture && !captures.empty()) break;
  }
  return captures;
}

std::optional<CaptureEvent> Tank::advanceToCapture(SimTime until) {
  std::vector<CaptureEvent> captures;
  while (now() < until) {
    substep(captures, true);
    if (!captures.empty()) return captures.front();
  }
  return std::nullopt;
}

std::vector<ModuleState> Tank::modules() const {
  std::vector<ModuleState> out;
  out.reserve(modules_.size());
  for (const Module& m : modules_) {
    const b2Vec2 q = m.body->GetPosition();
    const b2Vec2 v = m.body->GetLinearVelocity();
    out.push_back({m.id, Vec2(q.x, q.y), m.body->GetAngle(), Vec2(v.x, v.y)});
  }
  return out;
}

}  // namespace swarmbuild::tank
