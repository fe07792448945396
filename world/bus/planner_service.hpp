#pragma once

#include "world/bus/event_log.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/planner_node.hpp"

#include <cstdint>
#include <string>
#include <vector>

namespace swarmbuild {

/// The records a planner's log starts with, which replay needs first: the world (only outside
/// the 3-D world, so that 3-D logs keep their bytes), the starting status (with the site-safety
/// mode and the lease), the target in force, and the start census from `startCensusSource`
/// ("" for none). PlannerService::announceStart emits them; a model that drives a node without
/// the service (the async model) logs them itself.
std::vector<Message> startRecords(const PlannerNode& node, const std::string& startCensusSource);

/// A PlannerNode on a message bus, with its event log: it takes placement reports, target
/// changes, rate updates, censuses and robot faults from the bus and publishes site sets and
/// statuses. Every input it acts on (undecodable bytes included, as they came) and every output it
/// publishes is written to the log, stamped with the node's simulated clock, in the order it
/// handled them: the log alone rebuilds the node (replayLog). Republications are not logged.
///
/// Every placement report it hands to the node (duplicates and malformed ones included) is
/// answered at once, before the next plan, by a PlacementAck on channels::kPlacementAck with
/// the node's outcome, so that a reporter can resend a report until it is acknowledged. Acks
/// are not logged either: they follow from the reports.
///
/// Start records, the first events of every log (a replay needs them): a status kStarting with
/// the configuration, the target kInForce (version 0), and a census of the cubes built at the
/// start. The node, bus and log must outlive the service; one thread drives all three.
class PlannerService {
 public:
  /// Subscribes to the input channels at once (memq drops messages on channels with no
  /// subscriber). `log` may be null (no log).
  PlannerService(PlannerNode& node, MessageBus& bus, EventLogWriter* log);

  /// Publishes and logs the start records; `startCensusSource` names where the start cubes came
  /// from ("" for none).
  void announceStart(const std::string& startCensusSource);
  /// Hands `message` to the node as if it had arrived on the bus (logged the same way): for
  /// inputs given on the command line, e.g. a census file.
  void inject(const Message& message);
  /// After messages were handled: if the node needs it, plans, and publishes and logs the site
  /// set; then a status, if it planned or a counter changed. Flushes the log. Returns true if
  /// it planned.
  bool update();
  /// Publishes and logs a status now; `detail`, if not empty, replaces the node's own.
  void publishStatus(const std::string& detail = "");
  /// Publishes the latest site set and status again, not logged (for reporters that joined
  /// late or lost them).
  void republish();
  /// Publishes and logs the final status: complete, dead, or else kStopped with `detail`.
  void finish(const std::string& detail);

  /// Messages the node acted on, and those it ignored, so far.
  int64_t inputs() const { return inputs_; }
  int64_t ignored() const { return ignored_; }

 private:
  void onDelivery(const Delivery& delivery);
  void emit(const Message& message);
  void emitStatus(const PlannerStatus& status);
  void flush();

  PlannerNode* node_;
  MessageBus* bus_;
  EventLogWriter* log_;
  PlannerStatus published_;  // the last status published
  int64_t inputs_ = 0;
  int64_t ignored_ = 0;
};

}  // namespace swarmbuild
