#include "world/bus/messages.hpp"

#include <type_traits>

namespace swarmbuild {

std::string_view channelOf(const Message& message) {
  return std::visit(
      [](const auto& m) -> std::string_view {
        using T = std::decay_t<decltype(m)>;
        if constexpr (std::is_same_v<T, PlacementReport>) return channels::kPlacement;
        if constexpr (std::is_same_v<T, SiteSet>) return channels::kSites;
        if constexpr (std::is_same_v<T, PlannerStatus>) return channels::kStatus;
        if constexpr (std::is_same_v<T, TargetChange>) return channels::kTarget;
        if constexpr (std::is_same_v<T, RateUpdate>) return channels::kRates;
        if constexpr (std::is_same_v<T, Census>) return channels::kCensus;
        if constexpr (std::is_same_v<T, RobotState>) return channels::kRobotState;
        if constexpr (std::is_same_v<T, FaultEvent>) return channels::kFault;
        if constexpr (std::is_same_v<T, PlacementAck>) return channels::kPlacementAck;
        if constexpr (std::is_same_v<T, WorldRecord>) return channels::kWorld;
        if constexpr (std::is_same_v<T, RobotRoute>) return channels::kRobotRoute;
      },
      message);
}

SimTime utimeOf(const Message& message) {
  return std::visit([](const auto& m) { return m.utime; }, message);
}

const char* robotModeName(RobotMode mode) {
  switch (mode) {
    case RobotMode::kIdle:
      return "idle";
    case RobotMode::kToDepot:
      return "to depot";
    case RobotMode::kCarrying:
      return "carrying";
    case RobotMode::kDepositing:
      return "depositing";
    case RobotMode::kFailed:
      return "failed";
    case RobotMode::kPickingUp:
      return "picking up";
    case RobotMode::kBackingOff:
      return "backing off";
    case RobotMode::kWaiting:
      return "waiting";
    case RobotMode::kGone:
      return "gone";
    case RobotMode::kReplaced:
      return "replaced";
  }
  return "unknown";
}

const char* routeReasonName(RobotRoute::Reason reason) {
  switch (reason) {
    case RobotRoute::Reason::kToSite:
      return "to site";
    case RobotRoute::Reason::kToDepot:
      return "to depot";
    case RobotRoute::Reason::kResumed:
      return "resumed";
    case RobotRoute::Reason::kStep:
      return "step";
    case RobotRoute::Reason::kBlocked:
      return "blocked";
    case RobotRoute::Reason::kReplan:
      return "replan";
    case RobotRoute::Reason::kFailed:
      return "failed";
    case RobotRoute::Reason::kLeft:
      return "left";
  }
  return "unknown";
}

std::string_view toString(NodeState state) {
  switch (state) {
    case NodeState::kStarting:
      return "starting";
    case NodeState::kRunning:
      return "running";
    case NodeState::kComplete:
      return "complete";
    case NodeState::kDead:
      return "dead";
    case NodeState::kStopped:
      return "stopped";
  }
  return "unknown";
}

std::string_view toString(ReportOutcome outcome) {
  switch (outcome) {
    case ReportOutcome::kApplied:
      return "applied";
    case ReportOutcome::kConflict:
      return "conflict";
    case ReportOutcome::kHeld:
      return "held";
    case ReportOutcome::kDuplicate:
      return "duplicate";
    case ReportOutcome::kAlreadyFull:
      return "already full";
    case ReportOutcome::kNotInTarget:
      return "not in target";
    case ReportOutcome::kMalformed:
      return "malformed";
  }
  return "unknown";
}

}  // namespace swarmbuild
