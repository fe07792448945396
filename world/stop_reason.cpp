#include "world/stop_reason.hpp"

namespace swarmbuild {

std::string_view toString(StopReason reason) {
  switch (reason) {
    case StopReason::kComplete:
      return "complete";
    case StopReason::kPlannerDead:
      return "planner dead";
    case StopReason::kNoRobotLeft:
      return "no robot left";
    case StopReason::kBlockedByStalledRobots:
      return "blocked by stalled robots";
    case StopReason::kNoProgress:
      return "no progress";
    case StopReason::kTimeLimit:
      return "time limit";
    case StopReason::kNoEventLeft:
      return "no event left";
  }
  return "unknown";
}

}  // namespace swarmbuild
