#pragma once

#include <cmath>
#include <cstdint>

namespace swarmbuild {

/// Simulated time in microseconds since the start of a run: the one time type of world, agent
/// and planner logic (LCM's utime). Never the wall clock.
using SimTime = int64_t;

inline constexpr SimTime kMicrosPerSecond = 1'000'000;

/// Seconds to simulated time, rounded to the nearest microsecond.
inline SimTime fromSeconds(double seconds) {
  return static_cast<SimTime>(std::llround(seconds * static_cast<double>(kMicrosPerSecond)));
}
inline double toSeconds(SimTime t) {
  return static_cast<double>(t) / static_cast<double>(kMicrosPerSecond);
}

}  // namespace swarmbuild
