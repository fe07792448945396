#pragma once

#include <cstddef>
#include <span>

namespace swarmbuild {

/// The paper's section 6.5 estimate of the time left, seconds.
struct TimeEstimate {
  double expected = 0;   ///< 1 / (sum over promoted sites of 1 / mean serial cost).
  double normalLow = 0;  ///< 95 % interval for sampling uncertainty (normal, delta method).
  double normalHigh = 0;
  double gammaLow = 0;  ///< 95 % interval adding exponential arrivals: the 2.5 % quantile of
  double gammaHigh =
      0;               ///< Gamma(n, normalLow / n) and the 97.5 % one of Gamma(n, normalHigh / n).
  bool valid = false;  ///< False when nothing is promoted or nothing remains.
};

/// Sample statistics of the serial costs of the sequences that start at one promoted site.
struct SiteCostStats {
  int count = 0;        ///< Samples that end at the site.
  double mean = 0;      ///< Their mean serial cost, seconds (> 0).
  double variance = 0;  ///< Their unbiased variance, seconds^2 (count >= 2).
};

/// Estimates the remaining time when `remainingCubes` cubes are left and the promoted sites
/// have the given cost statistics. The parallel rate is the sum of the serial rates 1 / mean.
/// Each rate's variance follows by the delta method from the variance of its mean; sites with
/// a single sample use `pooledVariance` (the within-site variance pooled over the stage).
TimeEstimate estimateTimeRemaining(std::span<const SiteCostStats> sites, std::size_t remainingCubes,
                                   double pooledVariance);

}  // namespace swarmbuild
