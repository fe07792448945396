#pragma once

// The parameters of the physical tank (docs/fluidic.md gives each its unit and its reason).
//
// Units, in one place: one lattice cell is 1 cm, and Box2D's length unit is that centimetre
// (Box2D's tolerances are absolute, tuned for bodies of 0.1 to 10 units: in metres its 5 mm
// slop would be half a module). Time is in seconds, angles in radians inside the code (the
// snap tolerance flag is in degrees), masses in grams (a module's density is 1 g per cm² of
// its top-down area). Velocities are cm/s, accelerations cm/s², 2-D flow rates cm²/s (per unit
// depth of the layer).

#include "planner/config_fields.hpp"

namespace swarmbuild::tank {

/// The physical tank: fluid, agitation, sinks, modules and the time step.
struct TankConfig {
  int modules = 4;               ///< Free modules kept in the tank (the paper's trials: four).
  int margin = 5;                ///< cm of open floor between the structure's box and each wall.
  double stepRate = 60;          ///< Control steps per simulated second.
  int substeps = 4;              ///< Box2D steps per control step (forces re-applied each one).
  double dragTime = 0.25;        ///< s: a module's velocity relaxes to the fluid's in this time.
  double spinDragTime = 0.2;     ///< s: its spin decays in this time (angular drag).
  double agitation = 40;         ///< cm/s²: standard deviation of the random (OU) acceleration.
  double agitationTime = 0.4;    ///< s: correlation time of that acceleration.
  double spinAgitation = 30;     ///< rad/s²: standard deviation of the random angular one.
  double circulation = 1.5;      ///< cm/s: the jet's mean swirl speed at its core radius.
  double sinkStrength = 60;      ///< cm²/s drawn by each open sink (2-D flow per unit depth).
  double captureDistance = 0.3;  ///< cm from a sink cell's centre within which it captures.
  double snapTolerance = 15;     ///< degrees of misalignment a capture accepts.
  int flowResolution = 4;        ///< Flow grid points per cm.
  double friction = 0.3;         ///< Coulomb friction of module contacts.
  double restitution = 0.1;      ///< Bounce of module contacts.
  bool continuous = true;        ///< Box2D's continuous collision (time of impact) for modules.

  /// The field list (planner/config_fields.hpp): flags, checks and summary keys.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("modules", self.modules, "Free modules kept in the tank (a captured one is replaced)",
            checks::between(1, 200, "1 to 200 modules"));
    v.field("margin", self.margin, "Open floor between the structure and each tank wall, cm",
            checks::between(1, 100, "1 to 100 cm"));
    v.field("step-rate", self.stepRate, "Control steps per simulated second (Hz)",
            FieldCheck{10, 10000, false, false, {}, "10 to 10000 steps per second"});
    v.field("substeps", self.substeps, "Box2D steps per control step",
            checks::between(1, 64, "1 to 64 sub-steps"));
    v.field("drag-time", self.dragTime,
            "Seconds in which a module's velocity relaxes to the fluid's (linear drag)",
            checks::kPositiveSeconds);
    v.field("spin-drag-time", self.spinDragTime,
            "Seconds in which a module's spin decays (angular drag)", checks::kPositiveSeconds);
    v.field("agitation", self.agitation,
            "Standard deviation of the random agitating acceleration, cm/s^2 (0: none)",
            FieldCheck{0, 1e5, false, false, {}, "0 to 100000 cm/s^2"});
    v.field("agitation-time", self.agitationTime,
            "Correlation time of the agitation (Ornstein-Uhlenbeck), seconds",
            checks::kPositiveSeconds);
    v.field("spin-agitation", self.spinAgitation,
            "Standard deviation of the random angular acceleration, rad/s^2 (0: none)",
            FieldCheck{0, 1e5, false, false, {}, "0 to 100000 rad/s^2"});
    v.field("circulation", self.circulation,
            "Mean swirl of the inlet jet: fluid speed at the swirl's core radius, cm/s (0: none)",
            FieldCheck{0, 1000, false, false, {}, "0 to 1000 cm/s"});
    v.field("sink-strength", self.sinkStrength,
            "Fluid each open sink draws, cm^2/s (2-D flow per unit depth)",
            FieldCheck{0, 1e5, true, false, {}, "a flow > 0 and <= 100000 cm^2/s"});
    v.field("capture-distance", self.captureDistance,
            "A module whose centre is this close to an open sink's cell centre is captured, cm",
            FieldCheck{0, 0.5, true, false, {}, "more than 0 and at most 0.5 cm"});
    v.field("snap-tolerance", self.snapTolerance, "Misalignment a capture accepts, degrees",
            FieldCheck{0, 45, true, false, {}, "more than 0 and at most 45 degrees"});
    v.field("flow-resolution", self.flowResolution, "Flow grid points per cm",
            checks::between(1, 16, "1 to 16 points per cm"));
    v.field("friction", self.friction, "Coulomb friction coefficient of contacts",
            FieldCheck{0, 10, false, false, {}, "0 to 10"});
    v.field("restitution", self.restitution, "Restitution (bounce) of contacts",
            FieldCheck{0, 1, false, false, {}, "0 to 1"});
    v.field("continuous", self.continuous,
            "Box2D's continuous collision: time-of-impact sub-steps keep fast modules from "
            "tunnelling through cubes and walls");
  }

  /// Throws Error naming the flag for the first value out of range.
  void validate() const { validateFields(*this); }
};

}  // namespace swarmbuild::tank
