#pragma once

#include <cstddef>
#include <span>

namespace swarmbuild::tank {

/// The maximum-likelihood exponential fit of waiting times, some of them censored at a cap
/// (a trial stopped at `cap` seconds without an event), and a Kolmogorov-Smirnov test of it.
struct ExponentialFit {
  std::size_t trials = 0;
  std::size_t events = 0;    ///< Trials that ended in an event (not censored).
  std::size_t censored = 0;  ///< Trials stopped at the cap.
  double exposure = 0;       ///< Summed observed time, censored trials included, seconds.
  double rate = 0;           ///< Events / exposure, 1/s (the censored MLE).
  double rateLow = 0;        ///< 95 % interval of the rate (chi-square, see fitExponential).
  double rateHigh = 0;
  double mean = 0;           ///< 1 / rate, seconds (the MLE of the mean).
  double standardError = 0;  ///< mean / sqrt(events), seconds (from the Fisher information).
  double ksStatistic = 0;    ///< Kolmogorov-Smirnov distance of the uncensored times.
  double ksPValue = 1;       ///< Its p-value (Kolmogorov's distribution, Stephens' correction).
};

/// Fits `times` (seconds, each >= 0; censored[i]: trial i stopped at `cap` without an event).
/// The rate is events / exposure. Its 95 % interval is the chi-square one of a Poisson count
/// of events in the exposure, [chi2(0.025; 2d) / 2T, chi2(0.975; 2d + 2) / 2T] (exact for
/// uncensored data, conservative under censoring at a fixed cap; Cox 1953), from Boost.Math.
/// The KS test compares the uncensored times with the fitted exponential conditioned on an
/// event before the cap, F(t) / F(cap) (F itself when nothing is censored); its p-value is
/// Kolmogorov's limiting distribution at (sqrt(n) + 0.12 + 0.11 / sqrt(n)) D (Stephens 1970),
/// which is conservative here because the rate is fitted from the same data (Lilliefors).
/// With no event the rate, the mean and the test are undefined: rate 0, mean infinity,
/// p-value 1. `times` and `censored` have the same size.
ExponentialFit fitExponential(std::span<const double> times, std::span<const bool> censored,
                              double cap);

/// Kolmogorov's limiting distribution's upper tail: P(K > lambda) = 2 sum_{k>=1} (-1)^(k-1)
/// exp(-2 k² lambda²), 1 for lambda <= 0. (Boost.Math has it from 1.75; Debian 12 has 1.74.)
double kolmogorovTail(double lambda);

/// The p-value of a one-sample KS distance `d` over `n` points (Stephens' correction).
double kolmogorovSmirnovPValue(double d, std::size_t n);

}  // namespace swarmbuild::tank
