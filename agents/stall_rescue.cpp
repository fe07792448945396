#include "agents/stall_rescue.hpp"

#include <utility>

namespace swarmbuild {

StallRescue::StallRescue(EventQueue& queue, MessageBus& bus, double rescueAfterSeconds,
                         std::function<void()> delivered)
    : queue_(&queue),
      bus_(&bus),
      rescueAfter_(rescueAfterSeconds < 0 ? -1 : fromSeconds(rescueAfterSeconds)),
      delivered_(std::move(delivered)) {}

void StallRescue::publish(FaultKind kind, const std::string& robot, Cell cell,
                          const std::string& detail) {
  bus_->publish(Message{FaultEvent{queue_->now(), kind, robot, cell, detail}});
  if (delivered_) delivered_();
}

void StallRescue::stalled(const std::string& robot, Cell cell, const std::string& detail,
                          std::function<void()> carryOff) {
  if (!rescues()) {
    publish(FaultKind::kRobotAbandoned, robot, cell, detail + "; it stays for good");
    return;
  }
  publish(FaultKind::kRobotStalled, robot, cell, detail);
  queue_->after(rescueAfter_, [this, robot, cell, carryOff = std::move(carryOff)] {
    carryOff();
    ++rescued_;
    publish(FaultKind::kRobotRecovered, robot, cell, "carried off the lattice to a depot");
  });
}

}  // namespace swarmbuild
