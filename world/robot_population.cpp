#include "world/robot_population.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <utility>

namespace swarmbuild {

std::string_view toString(FailureMode mode) {
  return mode == FailureMode::kStall ? "stall" : "vanish";
}

FailureMode parseFailureMode(std::string_view text) {
  if (text == "stall") return FailureMode::kStall;
  if (text == "vanish") return FailureMode::kVanish;
  throw Error(fmt::format("--failure-mode {}: expected stall or vanish", text));
}

RobotPopulation::RobotPopulation(EventQueue& queue, Config config, std::function<void(int)> onFail,
                                 std::function<void()> onReplace)
    : queue_(&queue),
      config_(config),
      onFail_(std::move(onFail)),
      onReplace_(std::move(onReplace)) {}

int RobotPopulation::add() {
  failedAt_.push_back(-1);
  ++alive_;
  return size() - 1;
}

void RobotPopulation::scheduleFailure(int id, Rng& rng) {
  if (config_.failureRate <= 0) return;
  const double meanLife = 3600.0 / config_.failureRate;  // seconds
  const SimTime life = fromSeconds(rng.exponential(1.0 / meanLife));
  queue_->after(life, [this, id] { fail(id); });
}

void RobotPopulation::fail(int id) {
  if (!alive(id)) return;
  failedAt_[static_cast<std::size_t>(id)] = queue_->now();
  --alive_;
  if (onFail_) onFail_(id);
  if (config_.replaceAfterSeconds >= 0) {
    ++replacementsDue_;
    queue_->after(fromSeconds(config_.replaceAfterSeconds), [this] {
      --replacementsDue_;
      if (onReplace_) onReplace_();
    });
  }
}

}  // namespace swarmbuild
