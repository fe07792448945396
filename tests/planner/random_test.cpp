// The project's random streams: the generators against their published algorithms, and the
// bounded draws uniform and in range.
#include "planner/random.hpp"

#include <gtest/gtest.h>
#include <boost/math/distributions/chi_squared.hpp>

#include <array>
#include <cstdint>

namespace swarmbuild {
namespace {

TEST(RngTest, GivesThePublishedAlgorithmsOutputs) {
  // Computed with an independent Python transcription of SplitMix64, xoshiro256** and
  // xoroshiro128++ as Blackman and Vigna publish them (prng.di.unimi.it).
  Rng rng(42);
  EXPECT_EQ(rng.next(), 0x5c8961e1f2055d33ULL);
  EXPECT_EQ(rng.next(), 0xe182e8e848466886ULL);
  EXPECT_EQ(rng.next(), 0x9f7313650e290a18ULL);
  Rng seed(42);
  SmallRng small(seed);  // seeded with the stream's first two words
  EXPECT_EQ(small.next(), 0xf21dd6797d77d94bULL);
  EXPECT_EQ(small.next(), 0x7e0cce60e3c055bcULL);
  EXPECT_EQ(small.next(), 0xbab71536fa2dbeb1ULL);
  EXPECT_EQ(seed.next(), 0x9f7313650e290a18ULL);  // it took two
}

template <class Generator>
double uniformityPValue(Generator& gen, uint64_t n, int draws) {
  std::array<int, 16> count{};
  for (int i = 0; i < draws; ++i) ++count[gen.uniformBelow(n)];
  const double expected = static_cast<double>(draws) / static_cast<double>(n);
  double chi = 0;
  for (uint64_t k = 0; k < n; ++k) {
    const double d = count[k] - expected;
    chi += d * d / expected;
  }
  const boost::math::chi_squared dist(static_cast<double>(n - 1));
  return boost::math::cdf(boost::math::complement(dist, chi));
}

TEST(RngTest, BoundedDrawsAreUniform) {
  // Fixed seeds; a biased draw (a modulo, say, with n = 11) would need many more draws to
  // show, so this checks the plain uniformity, and the next test the unbiasing.
  Rng rng(7);
  Rng seed(8);
  SmallRng small(seed);
  for (uint64_t n : {2u, 3u, 10u, 16u}) {
    EXPECT_GT(uniformityPValue(rng, n, 80000), 1e-3) << "Rng, n = " << n;
    EXPECT_GT(uniformityPValue(small, n, 80000), 1e-3) << "SmallRng, n = " << n;
  }
}

TEST(RngTest, BoundedDrawsStayUnbiasedForHugeBounds) {
  // n = 3 * 2^62: a draw taken modulo n would land below 2^62 twice as often as above 2^63;
  // Lemire's rejection keeps the three quarters of [0, n) equally likely.
  const uint64_t n = 3ULL << 62;
  Rng rng(9);
  Rng seed(10);
  SmallRng small(seed);
  for (int g = 0; g < 2; ++g) {
    std::array<int, 3> third{};
    constexpr int kDraws = 30000;
    for (int i = 0; i < kDraws; ++i) {
      const uint64_t v = g == 0 ? rng.uniformBelow(n) : small.uniformBelow(n);
      ASSERT_LT(v, n);
      ++third[v >> 62];
    }
    for (int t : third) EXPECT_NEAR(t, kDraws / 3.0, 5 * 82) << "generator " << g;  // 5 sd
  }
}

}  // namespace
}  // namespace swarmbuild
