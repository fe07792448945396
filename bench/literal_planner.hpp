#pragma once
// The paper's method implemented literally, as the benchmarks' baseline (not part of the
// product): Algorithm 1 draws a random cube among all remaining ones and retries until it is
// removable, with the paper's breadth-first disconnection search from scratch
// (RemovingModuleDisconnectsStructure, the ground counted as one module touching every
// z == 0 cube); Algorithm 2 counts end cells over S samples per stage and promotes the N
// quickest; the Gillespie process picks the next arrival. Like the paper, it ignores
// reachability (so its results agree with the product only on shapes without cavities).

#include "maps/shape_map.hpp"
#include "planner/attachment_rates.hpp"

#include <cstdint>

namespace swarmbuild::bench {

struct LiteralRun {
  int placements = 0;
  double totalTime = 0;   ///< Simulated seconds.
  uint64_t removals = 0;  ///< Algorithm 1 removal steps.
  uint64_t draws = 0;     ///< Random cubes drawn (removals plus retries).
  bool stuck = false;
};

/// One literal Algorithm 1 run on the whole of `target` (nothing assembled): for sampling
/// throughput. Returns removals and draws in a LiteralRun (placements stays 0).
LiteralRun runLiteralSample(const ShapeMap& target, const AttachmentRates& rates, uint64_t seed);

/// One on-line assembly of `target` with the paper's method.
LiteralRun runLiteralAssembly(const ShapeMap& target, int samples, int sites,
                              const AttachmentRates& rates, uint64_t seed);

}  // namespace swarmbuild::bench
