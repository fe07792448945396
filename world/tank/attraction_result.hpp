#pragma once

// The outcome of the paper's Fig. 8 trials in the simulated tank: plain data, free of Box2D, for
// the figure drawn by the renderer plugin (world/view/renderer.hpp).

#include "world/tank/exponential_fit.hpp"

#include <vector>

namespace swarmbuild::tank {

/// One trial's outcome.
struct AttractionTrial {
  int configuration = 1;
  int trial = 0;    ///< 0, 1, ... within the configuration.
  double time = 0;  ///< Seconds from the sink opening to the capture (cap if censored).
  bool censored = false;
  double warmup = 0;  ///< The warm-up it had, seconds.
};

/// One configuration's trials and their fit.
struct AttractionResult {
  int configuration = 1;
  std::vector<AttractionTrial> trials;
  ExponentialFit fit;
};

}  // namespace swarmbuild::tank
