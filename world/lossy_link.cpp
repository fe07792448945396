#include "world/lossy_link.hpp"

#include <utility>

namespace swarmbuild {

LossyLink::LossyLink(EventQueue& queue, Config config, Rng rng)
    : queue_(&queue), config_(config), rng_(rng) {}

SimTime LossyLink::delay() {
  return config_.meanDelay > 0 ? fromSeconds(rng_.exponential(1.0 / config_.meanDelay)) : 0;
}

void LossyLink::send(const EventQueue::Action& deliver) {
  ++sent_;
  if (rng_.uniform01() < config_.loss) {
    ++lost_;
    return;
  }
  queue_->after(delay(), deliver);
  if (config_.duplication > 0 && rng_.uniform01() < config_.duplication) {
    ++duplicated_;
    queue_->after(delay(), deliver);
  }
}

ReportSender::ReportSender(EventQueue& queue, LossyLink& link, SimTime retry,
                           std::function<void(const Handle&)> deliver)
    : queue_(&queue), link_(&link), retry_(retry), deliver_(std::move(deliver)) {}

ReportSender::Handle ReportSender::send(PlacementReport report) {
  auto pending = std::make_shared<Pending>();
  pending->report = std::move(report);
  attempt(pending);
  return pending;
}

void ReportSender::attempt(const Handle& pending) {
  if (pending->acknowledged) return;
  link_->send([this, pending] { deliver_(pending); });
  queue_->after(retry_, [this, pending] { attempt(pending); });
}

void ReportSender::acknowledge(const Handle& pending, std::function<void()> settled) {
  link_->send([pending, settled = std::move(settled)] {
    pending->acknowledged = true;
    if (settled) settled();
  });
}

}  // namespace swarmbuild
