#include "world/stop_reason.hpp"

#include <array>
#include <cstddef>

namespace swarmbuild {

std::string_view toString(StopReason reason) {
  // In the order of the enum.
  static constexpr std::array<std::string_view, 7> kTexts = {
      "complete",    "planner dead", "no robot left", "blocked by stalled robots",
      "no progress", "time limit",   "no event left"};
  static_assert(static_cast<std::size_t>(StopReason::kNoEventLeft) + 1 == kTexts.size());
  return kTexts[static_cast<std::size_t>(reason)];
}

}  // namespace swarmbuild
