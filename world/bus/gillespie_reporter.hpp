#pragma once

#include "planner/attachment_rates.hpp"
#include "planner/random.hpp"
#include "world/bus/message_bus.hpp"
#include "world/bus/messages.hpp"

#include <cstdint>
#include <optional>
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
};

/// A GillespieReporter on a bus: takes site sets, publishes its reports. A site set it has
/// already answered, seen again, makes it send the same report again (same seq: the planner
/// counts a duplicate if the first got through), so a lost report does not stall the run.
class ReporterService {
 public:
  /// Subscribes at once; `bus` must outlive the service.
  ReporterService(GillespieReporter reporter, MessageBus& bus);

  /// After messages were handled: answers the newest site set (or resends). Returns true if
  /// it published.
  bool update();
  /// True once a site set said complete or stuck: nothing more to do.
  bool finished() const { return finalStatus_.has_value(); }
  /// The status of the last site set when finished (complete or stuck).
  std::optional<PlanStatus> finalStatus() const { return finalStatus_; }
  int64_t reports() const { return reports_; }
  int64_t resent() const { return resent_; }
  /// Site sets that could not be decoded.
  int64_t undecodable() const { return undecodable_; }
  const GillespieReporter& reporter() const { return reporter_; }

 private:
  GillespieReporter reporter_;
  MessageBus* bus_;
  std::optional<SiteSet> newest_;
  bool seenAgain_ = false;
  std::optional<PlanStatus> finalStatus_;
  int64_t reports_ = 0;
  int64_t resent_ = 0;
  int64_t undecodable_ = 0;
};

}  // namespace swarmbuild
