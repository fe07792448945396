// The robot controllers: all remember the sites they have read and pass over sites they gave up
// on for a while; they differ in which known site they head for, and in whether they wait in a
// depot before they leave.
#include "agents/robot_controller.hpp"
#include "maps/error.hpp"

#include <fmt/format.h>
#include <fmt/ranges.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <optional>
#include <utility>

namespace swarmbuild {

namespace {

// The memory both controllers keep, and the rules they share: a site is known until its lease
// ends or the robot sees it built; a site given up on is avoided for avoidSeconds; a trip that
// lasts longer than tripPatienceSeconds while sites are known ends at a depot.
class SiteMemoryController : public RobotController {
 public:
  explicit SiteMemoryController(const ControllerConfig& config) : config_(config) {}

  // Leaves as soon as it has a cube, and reads nothing in the depot (the "waiting" controller
  // overrides this).
  SimTime inDepot(const DepotReading&) override { return 0; }
  std::vector<SiteSighting> remembered(SimTime now) const override {
    std::vector<SiteSighting> out;
    for (const auto& [cell, known] : known_) {
      if (known.leaseEnd > now) out.push_back({cell, known.leaseEnd});
    }
    return out;
  }
  bool remembersAny(SimTime now) const override {
    return std::any_of(known_.begin(), known_.end(),
                       [now](const auto& entry) { return entry.second.leaseEnd > now; });
  }
  bool returnsToItsDepot() const override { return false; }
  void beginTrip(const RobotSenses&) override { avoid_.clear(); }

  void sense(const RobotSenses& senses, std::span<const SiteSighting> sightings,
             const std::function<bool(Cell)>& built) override {
    learn(sightings, senses.now);
    std::erase_if(known_, [&](const auto& entry) {
      return entry.second.leaseEnd <= senses.now || built(entry.first);
    });
  }

  RobotDecision decide(const RobotSenses& senses) override {
    if (tripTooLong(senses)) return {RobotDecision::Intent::kGoHome, {}};
    std::vector<Cell> sites;
    for (const auto& [cell, known] : known_) {
      if (!avoiding(cell, senses.now)) sites.push_back(cell);
    }
    if (sites.empty()) return {RobotDecision::Intent::kExplore, {}};
    rank(sites, senses);
    if (sites.size() > static_cast<std::size_t>(config_.sitesPerDecision)) {
      sites.resize(static_cast<std::size_t>(config_.sitesPerDecision));
    }
    return {RobotDecision::Intent::kGoToSite, std::move(sites)};
  }

  bool readyToDecide(const RobotSenses& senses) const override {
    const bool knowsSome = std::any_of(known_.begin(), known_.end(), [&](const auto& entry) {
      return !avoiding(entry.first, senses.now);
    });
    return knowsSome || tripTooLong(senses);
  }

  void giveUp(Cell site, const RobotSenses& senses) override {
    avoid_[site] = senses.now + fromSeconds(config_.avoidSeconds);
  }
  void deposited(Cell site) override { known_.erase(site); }
  bool keepsClear(Cell cell) const override { return known_.count(cell) != 0; }

 protected:
  struct Known {
    SimTime leaseEnd = 0;   // the latest lease end read for it
    SimTime firstSeen = 0;  // when it was first read (since it was last forgotten)
  };
  // Puts the candidate sites (known, not avoided; in cell order) best first.
  virtual void rank(std::vector<Cell>& sites, const RobotSenses& senses) const = 0;
  const Known& known(Cell site) const { return known_.at(site); }
  const ControllerConfig& config() const { return config_; }
  // Too long on one trip while knowing sites it cannot get to: a crowd. (A robot that knows no
  // site keeps exploring: going back would only restart its walk.)
  virtual bool tripTooLong(const RobotSenses& senses) const {
    return !known_.empty() && tripLonger(senses);
  }
  bool tripLonger(const RobotSenses& senses) const {
    return senses.now - senses.tripStart > fromSeconds(config_.tripPatienceSeconds);
  }
  // Forgets the sites whose lease has ended by `now`: no reading brings them back (a later
  // lease is a new sighting), and every choice passes over them.
  void forgetEnded(SimTime now) {
    if (now < nextLeaseEnd_) return;  // nothing has ended yet
    std::erase_if(known_, [now](const auto& entry) { return entry.second.leaseEnd <= now; });
    nextLeaseEnd_ = std::numeric_limits<SimTime>::max();
    for (const auto& [cell, known] : known_) {
      nextLeaseEnd_ = std::min(nextLeaseEnd_, known.leaseEnd);
    }
  }
  // Remembers `sightings` read at `now` (a later lease end renews a site known already).
  void learn(std::span<const SiteSighting> sightings, SimTime now) {
    for (const SiteSighting& s : sightings) {
      auto [it, added] = known_.try_emplace(s.site, Known{s.leaseEnd, now});
      if (!added) it->second.leaseEnd = std::max(it->second.leaseEnd, s.leaseEnd);
      nextLeaseEnd_ = std::min(nextLeaseEnd_, s.leaseEnd);  // a bound: renewals only raise it
    }
  }

 private:
  bool avoiding(Cell site, SimTime now) const {
    const auto it = avoid_.find(site);
    return it != avoid_.end() && it->second > now;
  }

  ControllerConfig config_;
  std::map<Cell, Known> known_;
  // No lease in known_ ends before this (a lower bound, exact after forgetEnded).
  SimTime nextLeaseEnd_ = std::numeric_limits<SimTime>::max();
  std::map<Cell, SimTime> avoid_;  // sites given up on, until when
};

// The nearest known site first (lattice distance from where the robot stands).
class NearestSiteController : public SiteMemoryController {
 public:
  using SiteMemoryController::SiteMemoryController;
  std::string_view name() const override { return "nearest"; }

 protected:
  void rank(std::vector<Cell>& sites, const RobotSenses& senses) const override {
    std::stable_sort(sites.begin(), sites.end(), [&](Cell a, Cell b) {
      return manhattan(a, senses.cell) < manhattan(b, senses.cell);
    });
  }
};

// The site known longest first (it has waited longest for a cube, and other robots are less
// likely to be on their way to it than to one just published); the nearer of two as old.
class OldestSiteController final : public SiteMemoryController {
 public:
  using SiteMemoryController::SiteMemoryController;
  std::string_view name() const override { return "oldest"; }

 private:
  void rank(std::vector<Cell>& sites, const RobotSenses& senses) const override {
    std::stable_sort(sites.begin(), sites.end(), [&](Cell a, Cell b) {
      const SimTime ta = known(a).firstSeen, tb = known(b).firstSeen;
      if (ta != tb) return ta < tb;
      return manhattan(a, senses.cell) < manhattan(b, senses.cell);
    });
  }
};

// As "nearest" on the lattice; in a depot it reads the depot's patch (agents/depot_patch.hpp).
// Knowing a site (from its memory or the patch's notes), it leaves while fewer than its depot's
// share of robots are out to sites: sites promoted times robotsPerSite is how many robots the
// swarm can keep busy, and each depot sends its share (at least one). Knowing none, it leaves
// only when no searcher from its depot is out. Everything it uses is read from the patch it
// stands on: no robot learns anything from another, or from a dispatcher.
class WaitingController final : public NearestSiteController {
 public:
  using NearestSiteController::NearestSiteController;
  std::string_view name() const override { return "waiting"; }

  SimTime inDepot(const DepotReading& depot) override {
    // The notes tell it where to go: it need not search the work area for a site. Notes it
    // learned in this stay, unwritten since, teach it nothing new: its memory changes only out
    // on the work area.
    if (!learnedNotes_ || learnedNotes_->first != depot.door ||
        learnedNotes_->second != depot.noteWrites) {
      learn(depot.notes, depot.now);
      learnedNotes_ = {depot.door, depot.noteWrites};
    }
    // A long wait leaves many leases ended: looking through them at every reading costs.
    forgetEnded(depot.now);
    const SimTime wait = fromSeconds(config().depotWaitSeconds);
    // Knowing no site, it would search the work area: one searcher per depot at a time.
    if (!remembersAny(depot.now)) return depot.explorersOut >= 1 ? wait : 0;
    const double share =
        config().robotsPerSite * depot.sitesPromoted / static_cast<double>(depot.depots);
    const int allowed = std::max(1, static_cast<int>(std::ceil(share)));
    return depot.robotsOut >= allowed ? wait : 0;
  }
  // Back where it left from, it rubs out its own mark: the marks count the robots out.
  bool returnsToItsDepot() const override { return true; }
  void beginTrip(const RobotSenses& senses) override {
    NearestSiteController::beginTrip(senses);
    learnedNotes_.reset();
  }

 private:
  std::optional<std::pair<Cell, uint64_t>> learnedNotes_;  // the patch and its note count
};

}  // namespace

std::vector<std::string_view> controllerNames() { return {"waiting", "nearest", "oldest"}; }

std::string parseControllerName(std::string_view name) {
  const std::vector<std::string_view> names = controllerNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    const std::vector<std::string_view> first(names.begin(), names.end() - 1);
    throw Error(fmt::format("--controller {}: expected {} or {}", name, fmt::join(first, ", "),
                            names.back()));
  }
  return std::string(name);
}

std::unique_ptr<RobotController> makeController(std::string_view name,
                                                const ControllerConfig& config) {
  const std::string known = parseControllerName(name);
  if (known == "waiting") return std::make_unique<WaitingController>(config);
  if (known == "oldest") return std::make_unique<OldestSiteController>(config);
  return std::make_unique<NearestSiteController>(config);
}

}  // namespace swarmbuild
