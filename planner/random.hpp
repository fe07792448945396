#pragma once

#include <cmath>
#include <cstdint>
#include <string_view>

namespace swarmbuild {

// 128-bit products for unbiased bounded draws (a GCC/Clang extension, hence __extension__).
__extension__ using Uint128 = unsigned __int128;

/// SplitMix64 step: the seed mixer behind every derived stream.
constexpr uint64_t splitMix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ULL;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ULL;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBULL;
  return x ^ (x >> 31);
}

/// A seed for the stream named `name` under `seed` (e.g. deriveSeed(master, "arrivals")).
/// FNV-1a over the name, then mixed: stable across platforms and compilers.
constexpr uint64_t deriveSeed(uint64_t seed, std::string_view name) {
  uint64_t h = 0xCBF29CE484222325ULL;
  for (char ch : name) h = (h ^ static_cast<unsigned char>(ch)) * 0x100000001B3ULL;
  return splitMix64(seed ^ splitMix64(h));
}

/// A seed for the index-th member of a family of streams (a stage, a sample of a stage).
constexpr uint64_t deriveSeed(uint64_t seed, uint64_t index) {
  return splitMix64(splitMix64(seed) ^ (index * 0xD1B54A32D192ED03ULL + 1));
}

/// A uniform integer in [0, n), n > 0, from the 64-bit draws of `gen`, without modulo bias
/// (Lemire's method: one multiplication, and a division only in the rare case that may be
/// biased).
template <class Generator>
uint64_t uniformBelowWith(Generator& gen, uint64_t n) {
  Uint128 m = static_cast<Uint128>(gen.next()) * n;
  auto low = static_cast<uint64_t>(m);
  if (low < n) {
    const uint64_t threshold = (0 - n) % n;
    while (low < threshold) {
      m = static_cast<Uint128>(gen.next()) * n;
      low = static_cast<uint64_t>(m);
    }
  }
  return static_cast<uint64_t>(m >> 64);
}

/// xoshiro256** pseudo-random generator with our own distributions, so that a seed gives the
/// same numbers with every standard library. Not thread safe: one generator per stream.
class Rng {
 public:
  explicit Rng(uint64_t seed) {
    for (uint64_t& word : s_) word = seed = splitMix64(seed);
  }

  /// 64 uniform random bits.
  uint64_t next() {
    const uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }

  /// Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
  uint64_t uniformBelow(uint64_t n) { return uniformBelowWith(*this, n); }

  /// Uniform double in [0, 1) with 53 random bits.
  double uniform01() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }

  /// Exponentially distributed with the given rate (> 0): mean 1 / rate.
  double exponential(double rate) { return -std::log1p(-uniform01()) / rate; }

 private:
  static constexpr uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s_[4];
};

/// xoroshiro128++ (Blackman and Vigna), the generator of the sampler's draws: two words of
/// state instead of four, because its hot loop keeps two samples' state in registers and has
/// too few of them. Seeded from an Rng stream, so that a sample still has a seed of its own.
class SmallRng {
 public:
  SmallRng() = default;
  explicit SmallRng(Rng& seed) : s0_(seed.next()), s1_(seed.next()) {
    if ((s0_ | s1_) == 0) s1_ = 1;  // the one state it must not have
  }

  uint64_t next() {
    const uint64_t s0 = s0_;
    uint64_t s1 = s1_;
    const uint64_t result = rotl(s0 + s1, 17) + s0;
    s1 ^= s0;
    s0_ = rotl(s0, 49) ^ s1 ^ (s1 << 21);
    s1_ = rotl(s1, 28);
    return result;
  }

  uint64_t uniformBelow(uint64_t n) { return uniformBelowWith(*this, n); }

 private:
  static constexpr uint64_t rotl(uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }
  uint64_t s0_ = 0;
  uint64_t s1_ = 1;
};

}  // namespace swarmbuild
