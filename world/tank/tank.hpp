#pragma once

// The physical tank (DESIGN.md section 4, Box2D): free modules tumble in agitated fluid seen
// from above, in one layer; open sinks in the structure's surface draw fluid, and with it
// modules, until one attaches. This file and tank.cpp are the only ones that see Box2D.

#include "maps/cell.hpp"
#include "planner/random.hpp"
#include "planner/sim_time.hpp"
#include "world/tank/flow_field.hpp"
#include "world/tank/tank_config.hpp"

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

namespace swarmbuild::tank {

/// A module that a sink attracted: it is now a static cube of the structure at `cell`.
struct CaptureEvent {
  SimTime t = 0;   ///< Simulated time of the capture since the tank was made.
  Cell cell;       ///< The sink's cell (z = 0).
  int module = 0;  ///< Identity of the captured module (0, 1, 2, ... in order of entry).
};

/// A free module's state, for tests and pictures.
struct ModuleState {
  int id = 0;
  Vec2 position;     ///< Centre, cm.
  double angle = 0;  ///< Radians.
  Vec2 velocity;     ///< cm/s.
};

/// The cells (z = 0) that bound a tank's work area: the floor spans [lo, hi] in x and y plus
/// the config's margin on every side.
struct WorkArea {
  Cell lo;
  Cell hi;
};

/// A Box2D world of one layer: walls round the work area, the structure's cubes (static), M
/// free modules (dynamic squares of side 1 cm with linear and angular drag), agitation and the
/// flow of the open sinks. Deterministic for a seed: the same calls give the same states
/// bit for bit. Not thread safe; one tank per thread.
class Tank {
 public:
  /// An empty tank (no modules yet, no cubes, no sinks) round `area`. Throws Error, naming the
  /// flag, for a config out of range or a tank with more than a million flow grid points.
  Tank(const TankConfig& config, const WorkArea& area, uint64_t seed);
  ~Tank();
  Tank(const Tank&) = delete;
  Tank& operator=(const Tank&) = delete;

  /// Adds a static cube at `cell` (z = 0); a sink at the cell closes. Re-solves the flow.
  void addCube(const Cell& cell);
  /// Opens a sink at the empty cell `cell`; re-solves the flow. Opening an open one does
  /// nothing. Throws Error if the cell holds a cube or lies outside the tank.
  void openSink(const Cell& cell);
  /// Closes the sink at `cell` if one is open; re-solves the flow.
  void closeSink(const Cell& cell);
  /// Makes `cells` (empty cells of the floor) the open sinks, in that order, with one solve of
  /// the flow: the sinks not among them close. Throws Error as openSink for a bad cell.
  void setSinks(const std::vector<Cell>& cells);
  bool sinkOpen(const Cell& cell) const;
  const std::vector<Cell>& cubes() const { return cubes_; }
  const std::vector<Cell>& openSinks() const { return sinks_; }

  /// Adds modules at uniformly random free places and angles, up to config.modules free ones.
  void scatterModules();

  /// Advances one control step (1 / stepRate s, in config.substeps Box2D steps). Returns the
  /// captures in it, in order.
  std::vector<CaptureEvent> step();
  /// Advances whole control steps until `until` (simulated time) is reached or passed, or
  /// a capture happens when `stopAtCapture`. Returns the captures.
  std::vector<CaptureEvent> advanceUntil(SimTime until, bool stopAtCapture);
  /// Advances Box2D step by Box2D step (each with the forcing a control step gives it) until
  /// the first capture, which ends the step it happens in: the other sinks capture nothing
  /// after it, so that a planner can change them at once. Returns nullopt if `until`
  /// (simulated time) is reached or passed first.
  std::optional<CaptureEvent> advanceToCapture(SimTime until);

  /// Simulated time since the tank was made (the sum of the sub-steps taken).
  SimTime now() const;
  double nowSeconds() const;

  std::vector<ModuleState> modules() const;
  const TankBounds& bounds() const { return bounds_; }
  /// Where new modules enter (the jet's inlet), cm.
  Vec2 inlet() const { return inlet_; }
  /// The fluid velocity at p: the sinks' potential flow plus the jet's mean swirl, cm/s.
  /// (The flow is solved here, at its first use after the cubes or the sinks changed.)
  Vec2 fluidVelocity(const Vec2& p) const;
  /// The flow field of the current cubes and sinks (solved first if they changed).
  const FlowField& flow() const;
  /// Box2D steps taken so far.
  int64_t substepsTaken() const { return substeps_; }

 private:
  struct Module;
  struct Physics;

  /// The cubes or the sinks changed: the flow is stale. The solve happens at the next
  /// use (updateFlow), so that a change of cubes and then of sinks costs one solve.
  void flowChanged();
  void updateFlow() const;
  /// One Box2D step with its forcing and captures, appended to `captures`; with `firstOnly`
  /// it stops at the first capture.
  void substep(std::vector<CaptureEvent>& captures, bool firstOnly);
  void addModule(const Vec2& position, double angle);
  bool cellInside(const Cell& cell) const;
  double gaussian();

  TankConfig config_;
  TankBounds bounds_;
  Vec2 inlet_;
  double swirlCore_;
  mutable FlowField flow_;  ///< Solved for cubes_ and sinks_ unless flowStale_.
  mutable bool flowStale_ = false;
  std::vector<Cell> cubes_;
  std::vector<Cell> sinks_;
  std::vector<Module> modules_;
  std::unique_ptr<Physics> physics_;
  Rng agitationRng_;
  Rng placementRng_;
  int64_t substeps_ = 0;
  int nextId_ = 0;
};

}  // namespace swarmbuild::tank
