#pragma once

// A whole planar assembly by physics: the planner node's promoted sites are opened as sinks in
// the Box2D tank (world/tank/tank.hpp), each capture is a placement reported to the node, which
// re-plans, and the sinks change (docs/fluidic.md).

#include "planner/assembly_run.hpp"
#include "planner/assembly_state.hpp"
#include "planner/config_fields.hpp"
#include "planner/sampling_planner.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"
#include "world/tank/tank_config.hpp"
#include "world/transport_model.hpp"

#include <array>
#include <cstdint>
#include <functional>
#include <vector>

namespace swarmbuild::tank {

/// The parameters of a fluidic assembly: the tank's and the simulated time limit. Four tank
/// defaults differ from the Fig. 8 trials' (docs/fluidic.md says why): 20 free modules (a
/// whole assembly needs a supply, the trials' four are the paper's), 2 flow grid points per cm
/// and 2 Box2D steps per control step without continuous collision (a whole assembly solves
/// the flow again for every cube and runs hundreds of simulated seconds).
struct FluidicConfig {
  TankConfig tank = assemblyTank();
  double maxSeconds = 1e6;  ///< Simulated seconds after which an incomplete run stops.

  /// The field list (planner/config_fields.hpp): flags, checks and summary keys.
  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    TankConfig::visitFields(self.tank, v);
    v.field("max-time", self.maxSeconds,
            "Simulated seconds after which an incomplete assembly stops", checks::kPositiveSeconds);
  }
  /// Throws Error naming the flag for the first value out of range.
  void validate() const { validateFields(*this); }

 private:
  static TankConfig assemblyTank() {
    TankConfig c;
    c.modules = 20;
    c.flowResolution = 2;
    c.substeps = 2;
    c.continuous = false;
    return c;
  }
};

/// One capture: which sink took which module, and how long the sink had been open.
struct FluidicCapture {
  SimTime t = 0;
  Cell cell;
  int configuration = 0;  ///< k of the site when the module attached.
  int module = 0;         ///< The captured module's identity (0, 1, ... in order of entry).
  int64_t siteEpoch = 0;  ///< The site set whose sink captured it.
  double openFor = 0;     ///< Seconds the sink had been open without a break.
  int sinksOpen = 0;      ///< Sinks open when it attached.
};

/// In-situ attraction by configuration k: the exposure (seconds that sinks of configuration k
/// were open, summed over sinks) and the captures; the rate's estimate is events / exposure,
/// as the tank's trials (world/tank/exponential_fit.hpp) with censoring.
struct InSituAttraction {
  int events = 0;
  double exposure = 0;
};

/// How a fluidic assembly went: the record of every transport model, and the physics'.
struct FluidicRun : TransportRun {
  std::vector<FluidicCapture> captures;
  /// Captures the rules refused (the cube attached all the same): must be 0.
  int illegalCaptures = 0;
  /// Captures at a cell that was not a site of the set in force: must be 0.
  int capturesOffSite = 0;
  std::array<InSituAttraction, 3> attraction{};  ///< By k = 1, 2, 3.
  int64_t physicsSteps = 0;                      ///< Box2D steps.
  int flowFactorisations = 0;                    ///< Of the flow matrix (one per new cube).
  AssemblyRun history;                           ///< The planner node's stages and placements.
};

/// Runs a planar assembly of `state` (its world must be planar) in a tank round the target's
/// bounding box. The planner node ("fluidic", master seed `seed`) plans; its sites become the
/// open sinks; each capture (the first ends the Box2D step it happens in) is deposited,
/// reported (reporter "tank", seq 1, 2, ...) and re-planned from. `onMessage` receives every
/// message with its simulated time, in the order of GillespieModel's log (world record, start
/// records, site sets, reports, final status), so `swarmbuild replay --check` reproduces it.
/// The tank's streams derive from (seed, "fluidic-tank"). Same inputs and seed, same run.
/// Throws Error for a config out of range or a state outside the planar world.
/// Throws the Error that runFluidicAssembly would throw before its first event (a config out
/// of range, a state outside the planar world, more modules than fit in the tank), so that a
/// command can refuse bad input before it writes anything.
void checkFluidicTank(const AssemblyState& state, const FluidicConfig& config, uint64_t seed);

FluidicRun runFluidicAssembly(const AssemblyState& state, SamplingPlanner planner,
                              const FluidicConfig& config, uint64_t seed,
                              const std::function<void(SimTime, const Message&)>& onMessage = {},
                              const std::function<void(std::size_t)>& onProgress = {});

}  // namespace swarmbuild::tank
