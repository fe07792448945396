#pragma once

// The paper's Fig. 8 experiment in the simulated tank: the time a sink takes to attract a
// module, in each of the three outlet configurations.

#include "planner/config_fields.hpp"
#include "world/tank/attraction_result.hpp"
#include "world/tank/tank.hpp"
#include "world/tank/tank_config.hpp"

#include <cstdint>
#include <functional>
#include <vector>

namespace swarmbuild::tank {

/// The trials of one run of the experiment, and the tank they run in.
struct AttractionConfig {
  int trials = 50;        ///< Trials per configuration (the paper: 50).
  double cap = 120;       ///< s: a trial with no capture by then is censored.
  double warmupMin = 2;   ///< s: agitation runs a uniform random time in [min, max] ...
  double warmupMax = 10;  ///< ... before the sink opens.
  TankConfig tank;

  template <class Self, class Visitor>
  static void visitFields(Self& self, Visitor& v) {
    v.field("trials", self.trials, "Trials per configuration",
            checks::between(1, 1000000, "1 to 1000000 trials"));
    v.field("cap", self.cap, "Simulated seconds after which a trial without a capture is censored",
            checks::kPositiveSeconds);
    v.field("warmup-min", self.warmupMin,
            "Shortest agitation before the sink opens, simulated seconds",
            checks::kSecondsAtLeastZero);
    v.field("warmup-max", self.warmupMax,
            "Longest agitation before the sink opens, simulated seconds",
            checks::kSecondsAtLeastZero);
    TankConfig::visitFields(self.tank, v);
  }

  /// Throws Error naming the flag for the first value out of range, or warm-ups out of order.
  void validate() const;
};

/// The small fixed structure of configuration k (1, 2 or 3): the sink's cell is (0, 0, 0);
/// k = 1 has no cube, k = 2 one cube beside it, k = 3 an L of three cubes with the sink in
/// its corner (two occupied neighbours).
std::vector<Cell> fixedStructure(int k);

/// What the trials cost: simulated seconds and Box2D steps, summed over trials.
struct AttractionCost {
  double simulatedSeconds = 0;
  int64_t substeps = 0;
};

/// Runs `config.trials` trials of configuration k. Each trial has its own tank and stream,
/// derived from (seed, k, trial), so a configuration's trials are the same whether it runs
/// alone or with the others. Modules start at random free places, agitation runs the random
/// warm-up, the sink opens, and the tank runs until the first capture or the cap.
/// `progress` (if set) is called after each trial. `config` must be valid.
std::vector<AttractionTrial> runAttractionTrials(const AttractionConfig& config, int k,
                                                 uint64_t seed, AttractionCost* cost = nullptr,
                                                 const std::function<void()>& progress = {});

}  // namespace swarmbuild::tank
