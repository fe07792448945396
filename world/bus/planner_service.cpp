#include "world/bus/planner_service.hpp"

#include "world/bus/message_codec.hpp"

#include <optional>
#include <string_view>
#include <variant>

namespace swarmbuild {

PlannerService::PlannerService(PlannerNode& node, MessageBus& bus, EventLogWriter* log)
    : node_(&node), bus_(&bus), log_(log) {
  for (std::string_view channel : {channels::kPlacement, channels::kTarget, channels::kRates,
                                   channels::kCensus, channels::kFault}) {
    bus_->subscribe(channel, [this](const Delivery& d) { onDelivery(d); });
  }
}

void PlannerService::onDelivery(const Delivery& d) {
  const int32_t version = node_->targetVersion();
  std::optional<PlacementAck> ack;
  if (d.message == nullptr) {
    node_->onUndecodable(d.channel, d.error);
  } else if (const auto* report = std::get_if<PlacementReport>(d.message)) {
    const ReportOutcome outcome = node_->onPlacement(*report);
    ack = PlacementAck{node_->now(), report->reporter, report->seq, report->cell, outcome};
  } else if (!node_->receive(*d.message)) {
    ++ignored_;  // e.g. a target announcement, our own included: nothing to act on or log
    return;
  }
  ++inputs_;
  if (log_ != nullptr) log_->write(node_->now(), d.channel, d.bytes);
  // Not logged: an ack follows from the report before it, and a replay does not need it.
  if (ack) bus_->publish(*ack);
  if (node_->targetVersion() != version) {
    const ShapeMap& target = node_->state().target();
    emit(TargetChange{node_->now(), TargetKind::kInForce, node_->targetVersion(), target.source(),
                      target.cells()});
  }
}

void PlannerService::inject(const Message& message) {
  const std::vector<uint8_t> bytes = encodeMessage(message);
  onDelivery({channelOf(message), bytes, &message, {}});
}

void PlannerService::emit(const Message& message) {
  bus_->publish(message);
  if (log_ != nullptr) log_->write(node_->now(), message);
}

void PlannerService::flush() {
  if (log_ != nullptr) log_->flush();
}

std::vector<Message> startRecords(const PlannerNode& node, const std::string& startCensusSource) {
  std::vector<Message> records;
  if (node.state().world() != LatticeWorld::k3d) {
    records.emplace_back(WorldRecord{node.now(), node.state().world()});
  }
  PlannerStatus status = node.status();
  status.state = NodeState::kStarting;
  records.emplace_back(status);
  const AssemblyState& state = node.state();
  records.emplace_back(TargetChange{node.now(), TargetKind::kInForce, node.targetVersion(),
                                    state.target().source(), state.target().cells()});
  records.emplace_back(Census{node.now(), startCensusSource, state.assembled()});
  return records;
}

void PlannerService::announceStart(const std::string& startCensusSource) {
  for (const Message& record : startRecords(*node_, startCensusSource)) {
    if (const auto* status = std::get_if<PlannerStatus>(&record)) {
      emitStatus(*status);
    } else {
      emit(record);
    }
  }
  flush();
}

bool PlannerService::update() {
  if (node_->needsPlan()) {
    // The status of the new plan goes out first: a reporter answers the site set at once, and
    // a recording of the bus (lcm-logger) should not find its report before this status.
    const SiteSet sites = node_->plan();
    emitStatus(node_->status());
    emit(sites);
    flush();
    return true;
  }
  // A report counted without changing the state (a duplicate, a cell outside the target, ...)
  // shows on the bus at once, too.
  const PlannerStatus status = node_->status();
  if (status.reports != published_.reports ||
      status.changesAccepted != published_.changesAccepted ||
      status.changesRefused != published_.changesRefused) {
    emitStatus(status);
  }
  flush();
  return false;
}

void PlannerService::emitStatus(const PlannerStatus& status) {
  emit(status);
  published_ = status;
}

void PlannerService::publishStatus(const std::string& detail) {
  PlannerStatus status = node_->status();
  if (!detail.empty()) status.detail = detail;
  emitStatus(status);
  flush();
}

void PlannerService::republish() {
  if (node_->lastSiteSet()) bus_->publish(*node_->lastSiteSet());
  bus_->publish(node_->status());
}

void PlannerService::finish(const std::string& detail) {
  PlannerStatus status = node_->status();
  if (status.state == NodeState::kRunning) {
    status.state = NodeState::kStopped;
    status.detail = detail;
  }
  emitStatus(status);
  flush();
}

}  // namespace swarmbuild
