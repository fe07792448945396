#pragma once

#include "planner/random.hpp"
#include "planner/sim_time.hpp"
#include "world/bus/messages.hpp"
#include "world/event_queue.hpp"

#include <cstdint>
#include <functional>
#include <memory>

namespace swarmbuild {

/// A one-way channel with loss, delay and duplication, in simulated time: each message is lost
/// with probability `loss`, else delivered after an exponential delay of mean `meanDelay`
/// seconds (at once for 0), and delivered a second time, after a delay of its own, with
/// probability `duplication`. Draws from its own stream only: one uniform for the loss, then
/// the delay, then (when duplication > 0) one uniform and maybe a second delay.
class LossyLink {
 public:
  struct Config {
    double loss = 0;         ///< Probability that a message is lost, [0, 1).
    double meanDelay = 0;    ///< Mean delay, seconds >= 0.
    double duplication = 0;  ///< Probability that a delivered message comes twice, [0, 1).
  };
  /// Messages are scheduled on `queue`, which must outlive the link.
  LossyLink(EventQueue& queue, Config config, Rng rng);

  /// Sends one message: `deliver` runs on arrival (twice if duplicated, never if lost).
  void send(const EventQueue::Action& deliver);

  int64_t sent() const { return sent_; }
  int64_t lost() const { return lost_; }
  int64_t duplicated() const { return duplicated_; }

 private:
  SimTime delay();

  EventQueue* queue_;
  Config config_;
  Rng rng_;
  int64_t sent_ = 0;
  int64_t lost_ = 0;
  int64_t duplicated_ = 0;
};

/// Placement reports sent until acknowledged (DESIGN.md section 3): a report goes over the link
/// at once and again every `retry` until its acknowledgement has come back over the same link,
/// so that neither a lost report nor a lost answer loses a cube.
class ReportSender {
 public:
  /// One report on its way; shared by the sender's retries and the caller.
  struct Pending {
    PlacementReport report;
    bool acknowledged = false;
  };
  using Handle = std::shared_ptr<Pending>;

  /// `deliver` runs when a copy of a report reaches the planner side.
  ReportSender(EventQueue& queue, LossyLink& link, SimTime retry,
               std::function<void(const Handle&)> deliver);

  /// Starts sending `report`; returns its handle.
  Handle send(PlacementReport report);
  /// The planner answers `pending`: the answer travels back over the link, and on arrival the
  /// report counts as acknowledged (no more retries) and `settled`, if set, runs.
  void acknowledge(const Handle& pending, std::function<void()> settled = {});

 private:
  void attempt(const Handle& pending);

  EventQueue* queue_;
  LossyLink* link_;
  SimTime retry_;
  std::function<void(const Handle&)> deliver_;
};

}  // namespace swarmbuild
