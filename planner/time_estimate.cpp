#include "planner/time_estimate.hpp"

#include <boost/math/distributions/gamma.hpp>

#include <algorithm>
#include <cmath>
#include <limits>

namespace swarmbuild {

TimeEstimate estimateTimeRemaining(std::span<const SiteCostStats> sites, std::size_t remainingCubes,
                                   double pooledVariance) {
  TimeEstimate e;
  if (sites.empty() || remainingCubes == 0) return e;
  double rate = 0;
  double rateVariance = 0;
  for (const SiteCostStats& s : sites) {
    const double variance = s.count >= 2 ? s.variance : pooledVariance;
    const double varianceOfMean = variance / std::max(1, s.count);
    rate += 1.0 / s.mean;
    // Var(1 / X) ~ Var(X) / E[X]^4.
    rateVariance += varianceOfMean / std::pow(s.mean, 4);
  }
  e.expected = 1.0 / rate;
  const double sd = std::sqrt(rateVariance) / (rate * rate);  // Var(1/R) ~ Var(R) / R^4
  e.normalLow = std::max(0.0, e.expected - 1.96 * sd);
  e.normalHigh = e.expected + 1.96 * sd;
  // The sum of n exponential arrival times with total mean T is Gamma(n, T / n).
  const double n = static_cast<double>(remainingCubes);
  const double low = std::max(e.normalLow, std::numeric_limits<double>::min());
  e.gammaLow = boost::math::quantile(boost::math::gamma_distribution<double>(n, low / n), 0.025);
  e.gammaHigh =
      boost::math::quantile(boost::math::gamma_distribution<double>(n, e.normalHigh / n), 0.975);
  e.valid = true;
  return e;
}

}  // namespace swarmbuild
