#include "planner/assembly_run.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"

#include <fmt/format.h>

#include <cmath>
#include <utility>

namespace swarmbuild {

uint64_t stageSeed(uint64_t seed, int64_t stage) {
  return deriveSeed(deriveSeed(seed, "stage"), static_cast<uint64_t>(stage));
}

ChangeOutcome applyTargetChange(AssemblyState& state, const ShapeMap& target, uint64_t seed,
                                SimTime now) {
  const std::size_t placed = state.assembled().size();
  ChangeOutcome outcome{placed, now, "target", target.source(), false, ""};
  try {
    validateAdmissible(target);
    AssemblyState next = state;
    next.setTarget(target);
    const uint64_t attemptSeed = deriveSeed(deriveSeed(seed, "retarget"), placed);
    if (findCompletion(next, attemptSeed, kRetargetAttempts)) {
      state = std::move(next);
      outcome.accepted = true;
    } else {
      outcome.reason =
          fmt::format("no assembly sequence from the {} built cubes to {} in {} attempts", placed,
                      target.source(), kRetargetAttempts);
    }
  } catch (const Error& e) {
    outcome.reason = e.what();
  }
  return outcome;
}

EstimateCoverage measureCoverage(const AssemblyRun& run) {
  EstimateCoverage c;
  if (!run.complete) return c;
  int inNormal = 0, inGamma = 0;
  double relativeError = 0;
  for (const StageRecord& s : run.stages) {
    if (!s.estimate.valid) continue;
    const double truth = toSeconds(run.totalTime - s.t);
    if (truth <= 0) continue;
    ++c.stages;
    inNormal += (truth >= s.estimate.normalLow && truth <= s.estimate.normalHigh) ? 1 : 0;
    inGamma += (truth >= s.estimate.gammaLow && truth <= s.estimate.gammaHigh) ? 1 : 0;
    relativeError += std::abs(s.estimate.expected - truth) / truth;
  }
  int inCalibrated = 0;
  double calibratedError = 0;
  for (const StageRecord& s : run.stages) {
    const double truth = toSeconds(run.totalTime - s.t);
    if (!s.calibrated.valid || truth <= 0) continue;
    ++c.calibratedStages;
    inCalibrated += (truth >= s.calibrated.low && truth <= s.calibrated.high) ? 1 : 0;
    calibratedError += std::abs(s.calibrated.expected - truth) / truth;
  }
  if (c.calibratedStages > 0) {
    c.calibrated = static_cast<double>(inCalibrated) / c.calibratedStages;
    c.calibratedMeanRelativeError = calibratedError / c.calibratedStages;
  }
  if (c.stages > 0) {
    c.normal = static_cast<double>(inNormal) / c.stages;
    c.gamma = static_cast<double>(inGamma) / c.stages;
    c.meanRelativeError = relativeError / c.stages;
  }
  return c;
}

}  // namespace swarmbuild
