#pragma once

#include "maps/cell.hpp"
#include "planner/attachment_rates.hpp"
#include "planner/random.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <map>
#include <optional>
#include <set>
#include <string>

namespace swarmbuild {

/// The paper's arrival process on the far side of a bus, for tests and demos: it answers each
/// new site set with one placement report, the next module arrival at one of its sites, drawn
/// exactly as GillespieArrivals draws it (site i at rate 1 / E[k_i] for the configuration k_i
/// the site set gives, delay exponential in the summed rate, from the stream
/// deriveSeed(seed, "arrivals")). So a planner node and one reporter in lock step make the
/// same run as `assemble` with the same seed. Simulated time only: the report's utime is the
/// site set's utime plus the delay.
class GillespieReporter {
 public:
  /// `name` is the reporter name on the bus; `trueRates` the environment's rates.
  GillespieReporter(std::string name, AttachmentRates trueRates, uint64_t seed);

  /// The report answering `sites`, or nothing for a set without sites (complete or stuck) or
  /// an epoch not newer than the last one answered. Sequence numbers count from 1.
  std::optional<PlacementReport> respond(const SiteSet& sites);
  /// The report of a reporter acting at simulated time `now` on `cached`, a site set it holds
  /// that may be older than the newest (a robot reading a lagging cache): one of the cached
  /// sites whose cell it has not reported itself, drawn as respond() draws among them (with
  /// the configurations the cached set gives), placed at `now` plus the delay and naming
  /// `cached.epoch`. Nothing for a set that is not kOk or has no such site. It does not know
  /// what other reporters filled: the planner counts those reports (already full, conflict).
  std::optional<PlacementReport> respondFrom(const SiteSet& cached, SimTime now);
  /// True if respondFrom(cached, ...) would report.
  bool hasUnreportedSite(const SiteSet& cached) const;

  const std::string& name() const { return name_; }
  /// The last report made, if any.
  const std::optional<PlacementReport>& lastReport() const { return last_; }
  /// The epoch last answered; -1 before the first.
  int64_t answeredEpoch() const { return answered_; }

 private:
  std::string name_;
  AttachmentRates rates_;
  Rng rng_;
  int64_t answered_ = -1;
  int64_t seq_ = 0;
  std::optional<PlacementReport> last_;
  std::set<Cell> reported_;  // every cell this reporter reported
};

/// A GillespieReporter on a bus: takes site sets, publishes its reports.
///
/// With `lag` 0 it answers the newest site set once. A site set it has already answered, seen
/// again, makes it send the same report again (same seq: the planner counts a duplicate if the
/// first got through), so a lost report does not stall the run.
///
/// With `lag` L > 0 its cache lags L site sets behind the planner, as a robot's cache does:
/// each time a newer site set arrives (epoch E), it acts on the set of epoch E - L (the oldest
/// it holds while it has seen fewer), or, if it has reported every site of that one, on the
/// next newer set that has one; the report names that set's epoch (siteEpoch), so the planner
/// sees reports on stale sets exactly as from lagging robots. When the newest set comes again
/// (the planner republishes: nothing newer is on its way, so the cache has caught up), it
/// resends its last report if the planner has not acknowledged it (PlacementAck), and else acts
/// on the newest set. Which epochs the planner publishes depends on how it batches reports, so
/// runs of several reporters do not repeat exactly; each draw is still from its own stream.
class ReporterService {
 public:
  /// Subscribes at once; `bus` must outlive the service. `lag` (site sets) must be >= 0.
  ReporterService(GillespieReporter reporter, MessageBus& bus, int lag = 0);

  /// After messages were handled: answers the newest site set (or resends; with a lag, acts
  /// on its lagging cache). Returns true if it published.
  bool update();
  /// True once a site set said complete or stuck: nothing more to do.
  bool finished() const { return finalStatus_.has_value(); }
  /// The status of the last site set when finished (complete or stuck).
  std::optional<PlanStatus> finalStatus() const { return finalStatus_; }
  int64_t reports() const { return reports_; }
  int64_t resent() const { return resent_; }
  /// Reports on a site set older than the newest one seen when it acted (lag > 0).
  int64_t staleReports() const { return stale_; }
  /// Site sets that could not be decoded.
  int64_t undecodable() const { return undecodable_; }
  const GillespieReporter& reporter() const { return reporter_; }

 private:
  void remember(const SiteSet& sites);  // lag > 0: keeps the newest lag + 1 site sets
  bool updateLagging();
  void publish(const PlacementReport& report);

  GillespieReporter reporter_;
  MessageBus* bus_;
  int lag_;
  std::optional<SiteSet> newest_;
  bool seenAgain_ = false;
  std::optional<PlanStatus> finalStatus_;
  int64_t reports_ = 0;
  int64_t resent_ = 0;
  int64_t stale_ = 0;
  int64_t undecodable_ = 0;
  // lag > 0
  std::map<int64_t, SiteSet> cache_;  // by epoch: the newest lag + 1 site sets seen
  int64_t actedOn_ = -1;              // the newest epoch it has acted on arriving
  bool acknowledged_ = false;         // the planner acknowledged the last report
};

}  // namespace swarmbuild
