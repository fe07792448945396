#include "world/bus/gillespie_reporter.hpp"

#include <utility>
#include <variant>
#include <vector>

namespace swarmbuild {

GillespieReporter::GillespieReporter(std::string name, AttachmentRates trueRates, uint64_t seed)
    : name_(std::move(name)), rates_(std::move(trueRates)), rng_(deriveSeed(seed, "arrivals")) {}

std::optional<PlacementReport> GillespieReporter::respond(const SiteSet& sites) {
  if (sites.status != PlanStatus::kOk || sites.sites.empty() || sites.epoch <= answered_) {
    return std::nullopt;
  }
  // The draw of GillespieArrivals::next, with k from the site set instead of the state (the
  // same number: the planner computed it on the state it planned for).
  std::vector<int> configurations;
  configurations.reserve(sites.sites.size());
  for (const Candidate& site : sites.sites) configurations.push_back(site.configuration);
  const Arrival arrival = drawArrival(configurations, rates_, rng_);
  answered_ = sites.epoch;
  last_ = PlacementReport{sites.utime + fromSeconds(arrival.delay), name_, ++seq_,
                          sites.sites[arrival.site].cell, sites.epoch};
  return last_;
}

ReporterService::ReporterService(GillespieReporter reporter, MessageBus& bus)
    : reporter_(std::move(reporter)), bus_(&bus) {
  bus_->subscribe(channels::kSites, [this](const Delivery& d) {
    if (d.message == nullptr) {
      ++undecodable_;
      return;
    }
    const auto& sites = std::get<SiteSet>(*d.message);
    if (sites.epoch == reporter_.answeredEpoch()) seenAgain_ = true;
    if (!newest_ || sites.epoch > newest_->epoch) newest_ = sites;
  });
}

bool ReporterService::update() {
  if (!newest_) return false;
  if (newest_->status != PlanStatus::kOk) {
    finalStatus_ = newest_->status;
    return false;
  }
  if (std::optional<PlacementReport> report = reporter_.respond(*newest_)) {
    bus_->publish(*report);
    ++reports_;
    seenAgain_ = false;
    return true;
  }
  if (seenAgain_ && reporter_.lastReport()) {
    bus_->publish(*reporter_.lastReport());
    ++resent_;
    seenAgain_ = false;
    return true;
  }
  return false;
}

}  // namespace swarmbuild
