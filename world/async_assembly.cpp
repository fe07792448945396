#include "world/async_assembly.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "world/bus/planner_node.hpp"
#include "world/event_queue.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <memory>

namespace swarmbuild {

void AsyncConfig::validate() const {
  auto positive = [](double v, const char* flag) {
    if (!(v > 0) || !std::isfinite(v)) {
      throw Error(fmt::format("{} {}: expected a positive number of seconds", flag, v));
    }
  };
  if (robots < 1 || robots > 100000) {
    throw Error(fmt::format("--robots {}: expected 1 to 100000", robots));
  }
  positive(tripSeconds, "--trip-time");
  positive(leaseSeconds, "--lease");
  positive(retrySeconds, "--retry");
  positive(republishSeconds, "--republish");
  positive(maxSeconds, "--max-time");
  if (!(messageDelay >= 0) || !std::isfinite(messageDelay)) {
    throw Error(fmt::format("--message-delay {}: expected seconds >= 0", messageDelay));
  }
  if (!(messageLoss >= 0 && messageLoss < 1)) {
    throw Error(fmt::format("--message-loss {}: expected a probability in [0, 1)", messageLoss));
  }
  if (!(duplication >= 0 && duplication < 1)) {
    throw Error(fmt::format("--duplication {}: expected a probability in [0, 1)", duplication));
  }
  if (!(robotFailureRate >= 0) || !std::isfinite(robotFailureRate)) {
    throw Error(fmt::format("--robot-failure-rate {}: expected failures per robot-hour >= 0",
                            robotFailureRate));
  }
}

std::string deathWitness(const AssemblyState& state, Cell around) {
  const GridLayout& layout = state.layout();
  const std::vector<CellState>& s = state.states();
  if (!layout.inBox(around)) return {};
  const int32_t i = layout.index(around);
  for (int d = 0; d < 6; ++d) {
    const int32_t step = layout.faceStride(d);
    int32_t j = i + step;
    int gap = 0;
    while (s[static_cast<std::size_t>(j)] == CellState::kRemaining) {
      j += step;
      ++gap;
    }
    if (gap > 0 && isOccupied(s[static_cast<std::size_t>(j)]) && isOccupied(s[i])) {
      return fmt::format("{} unfilled target cell{} between {} and {}", gap, gap == 1 ? "" : "s",
                         toString(around), toString(layout.cell(j)));
    }
  }
  return {};
}

namespace {

// The run's moving parts; a class so that the event actions can share them.
class AsyncWorld {
 public:
  AsyncWorld(const AssemblyState& state, SamplingPlanner planner, const AsyncConfig& config,
             uint64_t seed, const std::function<void(SimTime, const Message&)>& onMessage,
             const std::function<void(std::size_t, std::size_t)>& onProgress)
      : config_(config),
        physical_(state),
        node_("planner", state, std::move(planner), deriveSeed(seed, "planner")),
        robotRng_(deriveSeed(seed, "robots")),
        linkRng_(deriveSeed(seed, "links")),
        onMessage_(onMessage),
        onProgress_(onProgress) {
    config_.validate();
    node_.setLease(fromSeconds(config_.leaseSeconds));
    lease_ = fromSeconds(config_.leaseSeconds);
    for (int r = 0; r < config_.robots; ++r) addRobot();
  }

  AsyncRun run() {
    publish();
    scheduleRepublish();
    while (!stopped() && queue_.step()) {
    }
    if (run_.stopReason.empty()) run_.stopReason = "no event left";
    run_.complete = physical_.complete();
    run_.totalTime = queue_.now();
    run_.counters = node_.counters();
    if (!run_.complete) {
      run_.finalLive = findCompletion(physical_, deriveSeed(0x5afe, "final"), 16).has_value();
      if (!run_.finalLive && run_.deadStates == 0) {
        run_.deadStates = 1;
        run_.deadWitness = "no completion of the final state found (16 runs of Algorithm 1)";
      }
    }
    if (run_.plans > 0) {
      run_.meanNewSitesPerPlan = newSites_ / static_cast<double>(run_.plans);
      run_.meanPublishedSites = publishedSites_ / static_cast<double>(run_.plans);
    }
    for (const Robot& r : robots_) run_.robots.push_back(r.record);
    return std::move(run_);
  }

 private:
  struct Robot {
    RobotRecord record;
    bool alive = true;
    std::optional<SiteSet> cache;  // the newest site set it has heard
  };
  struct PendingReport {
    PlacementReport report;
    bool acknowledged = false;
  };

  bool stopped() {
    if (physical_.complete()) {
      run_.stopReason = "complete";
      return true;
    }
    if (node_.dead()) {
      run_.stopReason = "planner dead";
      return true;
    }
    if (alive_ == 0 && replacementsDue_ == 0) {
      run_.stopReason = "no robot left";
      return true;
    }
    if (!queue_.empty() && queue_.nextTime() > fromSeconds(config_.maxSeconds)) {
      run_.stopReason = "time limit";
      return true;
    }
    return false;
  }

  SimTime exponential(Rng& rng, double meanSeconds) {
    return fromSeconds(rng.exponential(1.0 / meanSeconds));
  }

  void addRobot() {
    const int id = static_cast<int>(robots_.size());
    robots_.emplace_back();
    ++alive_;
    queue_.after(exponential(robotRng_, config_.tripSeconds), [this, id] { visit(id); });
    if (config_.robotFailureRate > 0) {
      const SimTime life = exponential(robotRng_, 3600.0 / config_.robotFailureRate);
      queue_.after(life, [this, id] { fail(id); });
    }
  }

  void fail(int id) {
    Robot& r = robots_[static_cast<std::size_t>(id)];
    if (!r.alive) return;
    r.alive = false;
    r.record.failedAt = queue_.now();
    --alive_;
    if (config_.replaceAfterSeconds >= 0) {
      ++replacementsDue_;
      queue_.after(fromSeconds(config_.replaceAfterSeconds), [this] {
        --replacementsDue_;
        addRobot();
      });
    }
  }

  // Sends over a link: lost with the loss probability, else delivered after an exponential
  // delay, and once more with the duplication probability.
  void send(std::function<void()> deliver) {
    ++run_.messagesSent;
    if (linkRng_.uniform01() < config_.messageLoss) {
      ++run_.messagesLost;
      return;
    }
    const double mean = config_.messageDelay;
    queue_.after(mean > 0 ? exponential(linkRng_, mean) : 0, deliver);
    if (config_.duplication > 0 && linkRng_.uniform01() < config_.duplication) {
      ++run_.messagesDuplicated;
      queue_.after(mean > 0 ? exponential(linkRng_, mean) : 0, deliver);
    }
  }

  // A robot at the structure with a cube: it deposits on a cached site whose lease runs, whose
  // cell is empty and where the rules allow it, else it gives up and comes back later.
  void visit(int id) {
    Robot& robot = robots_[static_cast<std::size_t>(id)];
    if (!robot.alive) return;
    ++robot.record.trips;
    const SimTime now = queue_.now();
    std::vector<Cell> usable;
    if (robot.cache && robot.cache->utime + lease_ > now) {
      for (const Candidate& c : robot.cache->sites) {
        if (physical_.checkPlacement(c.cell) == PlacementVerdict::kLegal) usable.push_back(c.cell);
      }
    }
    if (usable.empty()) {
      ++robot.record.giveUps;
    } else {
      const Cell cell = usable[robotRng_.uniformBelow(usable.size())];
      deposit(id, cell, robot.cache->epoch);
    }
    queue_.after(exponential(robotRng_, config_.tripSeconds), [this, id] { visit(id); });
  }

  void deposit(int id, Cell cell, int64_t epoch) {
    Robot& robot = robots_[static_cast<std::size_t>(id)];
    if (physical_.checkPlacement(cell) != PlacementVerdict::kLegal) {
      ++run_.invalidPlacements;
      return;
    }
    physical_.place(cell);
    ++robot.record.deposits;
    const int step = static_cast<int>(run_.placements.size()) + 1;
    run_.placements.push_back({step, queue_.now(), cell, id, epoch});
    if (run_.deadStates == 0) {
      const std::string witness = deathWitness(physical_, cell);
      if (!witness.empty()) {
        run_.deadStates = 1;
        run_.deadAt = step;
        run_.deadWitness = witness;
      }
    }
    if (onProgress_ && (step % 16 == 0 || physical_.complete())) {
      onProgress_(physical_.assembled().size(), physical_.target().size());
    }
    // The cube itself reports (a robot that fails now loses nothing), until acknowledged.
    auto pending = std::make_shared<PendingReport>();
    pending->report = {queue_.now(), fmt::format("cube({},{},{})", cell.x, cell.y, cell.z), 1, cell,
                       epoch};
    sendReport(pending);
  }

  void sendReport(const std::shared_ptr<PendingReport>& pending) {
    if (pending->acknowledged) return;
    send([this, pending] { receiveReport(pending); });
    queue_.after(fromSeconds(config_.retrySeconds), [this, pending] { sendReport(pending); });
  }

  void receiveReport(const std::shared_ptr<PendingReport>& pending) {
    node_.onPlacement(pending->report);
    if (onMessage_) onMessage_(queue_.now(), Message{pending->report});
    send([pending] { pending->acknowledged = true; });
    if (node_.needsPlan()) publish();
  }

  void publish() {
    const auto start = std::chrono::steady_clock::now();  // a figure only, never a decision
    const std::size_t outstandingBefore = node_.outstanding().size();
    node_.tick(queue_.now());
    SiteSet sites = node_.plan();
    run_.planMillis.push_back(
        std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
            .count());
    ++run_.plans;
    int renewed = 0;
    for (const Candidate& c : sites.sites) renewed += c.count == 0 ? 1 : 0;
    newSites_ += static_cast<double>(sites.sites.size()) - renewed;
    publishedSites_ += static_cast<double>(sites.sites.size());
    run_.maxOutstanding =
        std::max(run_.maxOutstanding,
                 static_cast<int>(std::max(outstandingBefore, node_.outstanding().size())));
    if (onMessage_) onMessage_(queue_.now(), Message{sites});
    latest_ = std::make_shared<const SiteSet>(std::move(sites));
    broadcast(latest_);
  }

  void broadcast(const std::shared_ptr<const SiteSet>& sites) {
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      if (!robots_[r].alive) continue;
      send([this, r, sites] {
        Robot& robot = robots_[r];
        // Duplicates and stale sets are ignored: a cache keeps the newest epoch.
        if (!robot.cache || robot.cache->epoch < sites->epoch) robot.cache = *sites;
      });
    }
  }

  // Renews the leases even when nothing is reported (lost messages, a quiet spell), with a
  // fresh plan so that the set is safe with what is outstanding now.
  void scheduleRepublish() {
    queue_.after(fromSeconds(config_.republishSeconds), [this] {
      if (stopped()) return;
      if (queue_.now() - latest_->utime >= fromSeconds(config_.republishSeconds) / 2) publish();
      scheduleRepublish();
    });
  }

  AsyncConfig config_;
  AssemblyState physical_;  // the world's truth
  PlannerNode node_;        // what the planner knows
  Rng robotRng_;
  Rng linkRng_;
  EventQueue queue_;
  std::vector<Robot> robots_;
  int alive_ = 0;
  int replacementsDue_ = 0;
  SimTime lease_ = 0;
  std::shared_ptr<const SiteSet> latest_;
  double newSites_ = 0;
  double publishedSites_ = 0;
  AsyncRun run_;
  std::function<void(SimTime, const Message&)> onMessage_;
  std::function<void(std::size_t, std::size_t)> onProgress_;
};

}  // namespace

AsyncRun runAsyncAssembly(const AssemblyState& state, SamplingPlanner planner,
                          const AsyncConfig& config, uint64_t seed,
                          const std::function<void(SimTime, const Message&)>& onMessage,
                          const std::function<void(std::size_t, std::size_t)>& onProgress) {
  AsyncWorld world(state, std::move(planner), config, seed, onMessage, onProgress);
  return world.run();
}

}  // namespace swarmbuild
