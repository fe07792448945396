// The censored exponential fit and the Kolmogorov-Smirnov test on synthetic data of known law.
#include "world/tank/exponential_fit.hpp"

#include "planner/random.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <vector>

namespace {

using swarmbuild::Rng;
using swarmbuild::tank::ExponentialFit;
using swarmbuild::tank::fitExponential;

// n exponential times of `rate`, censored at `cap`.
ExponentialFit fitSample(Rng& rng, double rate, int n, double cap) {
  std::vector<double> times;
  const auto censored = std::make_unique<bool[]>(static_cast<std::size_t>(n));
  for (int i = 0; i < n; ++i) {
    const double t = rng.exponential(rate);
    times.push_back(std::min(t, cap));
    censored[static_cast<std::size_t>(i)] = t >= cap;
  }
  return fitExponential(times, {censored.get(), times.size()}, cap);
}

TEST(ExponentialFitTest, KolmogorovTailHasItsTabulatedValues) {
  // Kolmogorov's distribution: P(K > 1.36) = 0.0494, P(K > 1) = 0.2700, P(K > 0.5) = 0.9639.
  EXPECT_NEAR(swarmbuild::tank::kolmogorovTail(1.36), 0.0494, 2e-4);
  EXPECT_NEAR(swarmbuild::tank::kolmogorovTail(1.0), 0.2700, 2e-4);
  EXPECT_NEAR(swarmbuild::tank::kolmogorovTail(0.5), 0.9639, 2e-4);
  EXPECT_EQ(swarmbuild::tank::kolmogorovTail(0.0), 1.0);
}

TEST(ExponentialFitTest, RecoversAKnownRateWithCensoring) {
  Rng rng(2026);
  const double rate = 0.25;  // mean 4 s; a 10 s cap censors exp(-2.5) = 8 %
  const ExponentialFit dut = fitSample(rng, rate, 400, 10);
  EXPECT_EQ(dut.trials, 400u);
  EXPECT_EQ(dut.events + dut.censored, 400u);
  EXPECT_GT(dut.censored, 15u);
  EXPECT_LT(dut.rateLow, rate);
  EXPECT_GT(dut.rateHigh, rate);
  EXPECT_NEAR(dut.mean, 4.0, 3 * dut.standardError);
  EXPECT_GT(dut.ksPValue, 0.05);
}

TEST(ExponentialFitTest, TheIntervalCoversAtItsLevel) {
  // 1000 samples of 50 (the paper's trial count): the 95 % interval should cover the rate in
  // about 95 % of them (binomial sd 0.7 %; the interval is conservative under censoring).
  Rng rng(11);
  int covered = 0, rejected = 0;
  for (int s = 0; s < 1000; ++s) {
    const ExponentialFit f = fitSample(rng, 0.2, 50, 20);
    if (f.rateLow <= 0.2 && 0.2 <= f.rateHigh) ++covered;
    if (f.ksPValue < 0.05) ++rejected;
  }
  EXPECT_GE(covered, 930) << covered;  // 951 with this seed
  EXPECT_LE(covered, 985) << covered;
  // KS against a fitted rate is conservative (Lilliefors): it rejects true data rarely.
  EXPECT_LE(rejected, 50) << rejected;  // 5 with this seed
}

TEST(ExponentialFitTest, KsRejectsClearlyNonExponentialData) {
  Rng rng(5);
  std::vector<double> times;
  for (int i = 0; i < 100; ++i) times.push_back(4 + 2 * rng.uniform01());  // uniform on [4, 6]
  const auto censored = std::make_unique<bool[]>(times.size());
  const ExponentialFit dut = fitExponential(times, {censored.get(), times.size()}, 100);
  EXPECT_EQ(dut.censored, 0u);
  EXPECT_NEAR(dut.mean, 5.0, 0.2);
  EXPECT_LT(dut.ksPValue, 1e-6);
}

TEST(ExponentialFitTest, AllCensoredHasNoRate) {
  const std::vector<double> times = {30, 30, 30};
  const bool censored[] = {true, true, true};
  const ExponentialFit dut = fitExponential(times, censored, 30);
  EXPECT_EQ(dut.events, 0u);
  EXPECT_EQ(dut.rate, 0.0);
  EXPECT_TRUE(std::isinf(dut.mean));
  EXPECT_GT(dut.rateHigh, 0.0);  // the upper bound still says something: 3.69 / 180
  EXPECT_NEAR(dut.rateHigh, 7.3778 / 2 / 90, 1e-3);
}

}  // namespace
