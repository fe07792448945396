#pragma once

#include "planner/sampling_planner.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swarmbuild {

/// Flags shared by the planning subcommands.
struct PlanningOptions {
  std::string shape = "hand";  ///< MAP: a file or a built-in name.
  std::string assembled;       ///< Optional MAP of cubes already built.
  PlannerConfig planner;
  std::string rates = "experimental";
  uint64_t seed = 1;
};

/// `swarmbuild assemble`: an on-line assembly under the paper's arrival model.
struct AssembleOptions {
  PlanningOptions planning;
  std::string out = "out/assemble";
  std::vector<std::string> retargets;    ///< "STEP:MAP"
  std::vector<std::string> rateChanges;  ///< "STEP:RATES"
  bool quiet = false;
};

/// Each returns the process exit code; bad input throws Error (exit code 2 in main).
int runAssemble(const AssembleOptions& options);
int runPlan(const PlanningOptions& options);
int runCheck(const std::string& shape, bool json, uint64_t seed);
int runShapes(bool json);

}  // namespace swarmbuild
