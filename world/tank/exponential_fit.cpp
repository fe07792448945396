#include "world/tank/exponential_fit.hpp"

#include "maps/error.hpp"

#include <boost/math/distributions/chi_squared.hpp>

#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace swarmbuild::tank {

double kolmogorovTail(double lambda) {
  if (lambda <= 0) return 1;
  // Below 0.2 the tail is 1 to double precision (P(K <= 0.2) < 1e-14), and the alternating
  // series would need many terms; above, it converges in a few.
  if (lambda < 0.2) return 1;
  double sum = 0;
  double sign = 1;
  for (int k = 1; k <= 100; ++k) {
    const double term = std::exp(-2.0 * k * k * lambda * lambda);
    sum += sign * term;
    if (term < 1e-16) break;
    sign = -sign;
  }
  return std::clamp(2 * sum, 0.0, 1.0);
}

double kolmogorovSmirnovPValue(double d, std::size_t n) {
  if (n == 0) return 1;
  const double root = std::sqrt(static_cast<double>(n));
  return kolmogorovTail((root + 0.12 + 0.11 / root) * d);
}

ExponentialFit fitExponential(std::span<const double> times, std::span<const bool> censored,
                              double cap) {
  SWARMBUILD_DEMAND(times.size() == censored.size(), "one censoring flag per time");
  ExponentialFit fit;
  fit.trials = times.size();
  std::vector<double> observed;
  for (std::size_t i = 0; i < times.size(); ++i) {
    fit.exposure += times[i];
    if (censored[i]) {
      ++fit.censored;
    } else {
      observed.push_back(times[i]);
    }
  }
  fit.events = observed.size();
  if (fit.events == 0 || !(fit.exposure > 0)) {
    fit.mean = std::numeric_limits<double>::infinity();
    fit.standardError = std::numeric_limits<double>::infinity();
    if (fit.exposure > 0) {
      const boost::math::chi_squared upper(2.0);
      fit.rateHigh = boost::math::quantile(upper, 0.975) / (2 * fit.exposure);
    }
    return fit;
  }
  const auto d = static_cast<double>(fit.events);
  fit.rate = d / fit.exposure;
  fit.mean = 1 / fit.rate;
  fit.standardError = fit.mean / std::sqrt(d);
  const boost::math::chi_squared lower(2 * d), upper(2 * d + 2);
  fit.rateLow = boost::math::quantile(lower, 0.025) / (2 * fit.exposure);
  fit.rateHigh = boost::math::quantile(upper, 0.975) / (2 * fit.exposure);

  std::sort(observed.begin(), observed.end());
  const double norm = fit.censored > 0 ? -std::expm1(-fit.rate * cap) : 1.0;
  const auto n = static_cast<double>(observed.size());
  for (std::size_t i = 0; i < observed.size(); ++i) {
    const double f = -std::expm1(-fit.rate * observed[i]) / norm;
    const auto rank = static_cast<double>(i);
    fit.ksStatistic = std::max({fit.ksStatistic, (rank + 1) / n - f, f - rank / n});
  }
  fit.ksPValue = kolmogorovSmirnovPValue(fit.ksStatistic, observed.size());
  return fit;
}

}  // namespace swarmbuild::tank
