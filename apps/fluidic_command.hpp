#pragma once

#include "apps/commands.hpp"
#include "world/tank/fluidic_assembly.hpp"

#include <string>

namespace swarmbuild {

/// `swarmbuild fluidic`: a whole planar assembly by physics, the planner's sites opened as
/// sinks in the simulated tank (world/tank/fluidic_assembly.hpp; docs/fluidic.md).
struct FluidicOptions {
  PlanningOptions planning;  ///< Its world is always the planar one.
  tank::FluidicConfig config;
  std::string out = "out/fluidic";
  bool quiet = false;
};

/// Runs it and writes placements.csv, stages.csv, summary.json and events.lcm into --out.
/// Returns 0; 3 for a dead state or a capture the rules refused. Bad input throws Error.
int runFluidicCommand(const FluidicOptions& options);

}  // namespace swarmbuild
