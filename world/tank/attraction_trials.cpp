#include "world/tank/attraction_trials.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"

#include <fmt/format.h>

namespace swarmbuild::tank {

void AttractionConfig::validate() const {
  validateFields(*this);
  if (warmupMax < warmupMin) {
    throw Error(
        fmt::format("--warmup-max {}: expected at least --warmup-min ({})", warmupMax, warmupMin));
  }
}

std::vector<Cell> fixedStructure(int k) {
  SWARMBUILD_DEMAND(k >= 1 && k <= 3, "a configuration is 1, 2 or 3");
  if (k == 1) return {};
  if (k == 2) return {{1, 0, 0}};
  return {{1, 0, 0}, {1, 1, 0}, {0, 1, 0}};
}

std::vector<AttractionTrial> runAttractionTrials(const AttractionConfig& config, int k,
                                                 uint64_t seed, AttractionCost* cost,
                                                 const std::function<void()>& progress) {
  const Cell sink{0, 0, 0};
  // The same work area for every configuration: the L's box, so that the tanks are alike.
  const WorkArea area{{0, 0, 0}, {1, 1, 0}};
  const uint64_t family = deriveSeed(seed, fmt::format("tank-configuration-{}", k));
  std::vector<AttractionTrial> trials;
  trials.reserve(static_cast<std::size_t>(config.trials));
  for (int t = 0; t < config.trials; ++t) {
    const uint64_t trialSeed = deriveSeed(family, static_cast<uint64_t>(t));
    Rng warmupRng(deriveSeed(trialSeed, "warmup"));
    Tank world(config.tank, area, trialSeed);
    for (const Cell& c : fixedStructure(k)) world.addCube(c);
    world.scatterModules();
    const double warmup =
        config.warmupMin + warmupRng.uniform01() * (config.warmupMax - config.warmupMin);
    world.advanceUntil(fromSeconds(warmup), false);
    const SimTime opened = world.now();
    world.openSink(sink);
    const std::vector<CaptureEvent> captures =
        world.advanceUntil(opened + fromSeconds(config.cap), true);
    AttractionTrial r;
    r.configuration = k;
    r.trial = t;
    r.warmup = toSeconds(opened);
    if (captures.empty()) {
      r.time = config.cap;
      r.censored = true;
    } else {
      r.time = toSeconds(captures.front().t - opened);
    }
    trials.push_back(r);
    if (cost != nullptr) {
      cost->simulatedSeconds += world.nowSeconds();
      cost->substeps += world.substepsTaken();
    }
    if (progress) progress();
  }
  return trials;
}

}  // namespace swarmbuild::tank
