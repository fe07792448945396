#include "world/async_assembly.hpp"

#include "maps/error.hpp"
#include "planner/random.hpp"
#include "planner/rules.hpp"
#include "world/bus/planner_node.hpp"
#include "world/bus/planner_service.hpp"
#include "world/event_queue.hpp"
#include "world/lossy_link.hpp"
#include "world/robot_population.hpp"

#include <fmt/format.h>

#include <chrono>
#include <cmath>
#include <memory>

namespace swarmbuild {

namespace {

// The asynchronous deposit model as a transport model: depositors that visit the structure
// at exponential intervals, a lossy link each way, and the planner node called directly.
class AsyncModel final : public TransportModel {
 public:
  AsyncModel(const AssemblyState& state, SamplingPlanner planner, const AsyncConfig& config,
             uint64_t seed, const std::function<void(SimTime, const Message&)>& onMessage,
             const std::function<void(std::size_t)>& onProgress)
      : config_(config),
        world_(state, seed, run_, onProgress),
        node_("planner", state, std::move(planner), deriveSeed(seed, "planner")),
        robotRng_(deriveSeed(seed, "robots")),
        link_(world_.queue(), {config.messageLoss, config.messageDelay, config.duplication},
              Rng(deriveSeed(seed, "links"))),
        reports_(world_.queue(), link_, fromSeconds(config.retrySeconds),
                 [this](const ReportSender::Handle& pending) { receiveReport(pending); }),
        population_(
            world_.queue(), {config.robotFailureRate, config.replaceAfterSeconds},
            [this](int id) {
              robots_[static_cast<std::size_t>(id)].record.failedAt = world_.now();
            },
            [this] { addRobot(); }),
        onMessage_(onMessage) {
    node_.setLease(fromSeconds(config_.leaseSeconds));
    lease_ = fromSeconds(config_.leaseSeconds);
    for (int r = 0; r < config_.robots; ++r) addRobot();
  }

  AsyncRun run() {
    world_.run(*this);
    return std::move(run_);
  }

  void start() override {
    if (onMessage_) {
      for (const Message& record : startRecords(node_, "")) onMessage_(world_.now(), record);
    }
    publish();
    scheduleRepublish();
  }

  std::optional<StopReason> stopReason() override {
    if (world_.physical().complete()) return StopReason::kComplete;
    if (node_.dead()) return StopReason::kPlannerDead;
    if (population_.extinct()) return StopReason::kNoRobotLeft;
    if (world_.nextEventAfter(fromSeconds(config_.maxSeconds))) return StopReason::kTimeLimit;
    return std::nullopt;
  }

  void finish() override {
    run_.counters = node_.counters();
    run_.messagesSent = link_.sent();
    run_.messagesLost = link_.lost();
    run_.messagesDuplicated = link_.duplicated();
    if (run_.plans > 0) {
      run_.meanNewSitesPerPlan = newSites_ / static_cast<double>(run_.plans);
      run_.meanPublishedSites = publishedSites_ / static_cast<double>(run_.plans);
    }
    for (const Robot& r : robots_) run_.robots.push_back(r.record);
  }

 private:
  struct Robot {
    RobotRecord record;
    std::optional<SiteSet> cache;  // the newest site set it has heard
  };

  SimTime exponential(Rng& rng, double meanSeconds) {
    return fromSeconds(rng.exponential(1.0 / meanSeconds));
  }

  void addRobot() {
    const int id = population_.add();
    robots_.emplace_back();
    world_.queue().after(exponential(robotRng_, config_.tripSeconds), [this, id] { visit(id); });
    population_.scheduleFailure(id, robotRng_);
  }

  // A robot at the structure with a cube: it deposits on a cached site whose lease runs, whose
  // cell is empty and where the rules allow it, else it gives up and comes back later.
  void visit(int id) {
    if (!population_.alive(id)) return;
    Robot& robot = robots_[static_cast<std::size_t>(id)];
    ++robot.record.trips;
    const SimTime now = world_.now();
    std::vector<Cell> usable;
    if (robot.cache && robot.cache->utime + lease_ > now) {
      for (const Candidate& c : robot.cache->sites) {
        if (world_.physical().checkPlacement(c.cell) == PlacementVerdict::kLegal) {
          usable.push_back(c.cell);
        }
      }
    }
    if (usable.empty()) {
      ++robot.record.giveUps;
    } else {
      const Cell cell = usable[robotRng_.uniformBelow(usable.size())];
      deposit(id, cell, robot.cache->epoch);
    }
    world_.queue().after(exponential(robotRng_, config_.tripSeconds), [this, id] { visit(id); });
  }

  void deposit(int id, Cell cell, int64_t epoch) {
    if (!world_.deposit(cell, id, epoch)) return;
    ++robots_[static_cast<std::size_t>(id)].record.deposits;
    // The cube itself reports (a robot that fails now loses nothing), until acknowledged.
    reports_.send(
        {world_.now(), fmt::format("cube({},{},{})", cell.x, cell.y, cell.z), 1, cell, epoch});
  }

  void receiveReport(const ReportSender::Handle& pending) {
    node_.onPlacement(pending->report);
    if (onMessage_) onMessage_(world_.now(), Message{pending->report});
    reports_.acknowledge(pending);
    if (node_.needsPlan()) publish();
  }

  void publish() {
    const auto start = std::chrono::steady_clock::now();  // a figure only, never a decision
    const std::size_t outstandingBefore = node_.outstanding().size();
    node_.tick(world_.now());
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
    if (onMessage_) onMessage_(world_.now(), Message{sites});
    latest_ = std::make_shared<const SiteSet>(std::move(sites));
    broadcast(latest_);
  }

  void broadcast(const std::shared_ptr<const SiteSet>& sites) {
    for (std::size_t r = 0; r < robots_.size(); ++r) {
      if (!population_.alive(static_cast<int>(r))) continue;
      link_.send([this, r, sites] {
        Robot& robot = robots_[r];
        // Duplicates and stale sets are ignored: a cache keeps the newest epoch.
        if (!robot.cache || robot.cache->epoch < sites->epoch) robot.cache = *sites;
      });
    }
  }

  // Renews the leases even when nothing is reported (lost messages, a quiet spell), with a
  // fresh plan so that the set is safe with what is outstanding now.
  void scheduleRepublish() {
    world_.queue().after(fromSeconds(config_.republishSeconds), [this] {
      if (stopReason()) return;
      if (world_.now() - latest_->utime >= fromSeconds(config_.republishSeconds) / 2) publish();
      scheduleRepublish();
    });
  }

  AsyncConfig config_;
  AsyncRun run_;
  ConstructionWorld world_;
  PlannerNode node_;  // what the planner knows
  Rng robotRng_;
  LossyLink link_;
  ReportSender reports_;
  RobotPopulation population_;
  std::vector<Robot> robots_;
  SimTime lease_ = 0;
  std::shared_ptr<const SiteSet> latest_;
  double newSites_ = 0;
  double publishedSites_ = 0;
  std::function<void(SimTime, const Message&)> onMessage_;
};

}  // namespace

AsyncRun runAsyncAssembly(const AssemblyState& state, SamplingPlanner planner,
                          const AsyncConfig& config, uint64_t seed,
                          const std::function<void(SimTime, const Message&)>& onMessage,
                          const std::function<void(std::size_t)>& onProgress) {
  config.validate();
  AsyncModel model(state, std::move(planner), config, seed, onMessage, onProgress);
  return model.run();
}

}  // namespace swarmbuild
