#include "world/bus/gillespie_reporter.hpp"

#include "maps/error.hpp"

#include <fmt/format.h>

#include <algorithm>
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
  reported_.insert(last_->cell);
  return last_;
}

bool GillespieReporter::hasUnreportedSite(const SiteSet& cached) const {
  if (cached.status != PlanStatus::kOk) return false;
  for (const Candidate& site : cached.sites) {
    if (reported_.count(site.cell) == 0) return true;
  }
  return false;
}

std::optional<PlacementReport> GillespieReporter::respondFrom(const SiteSet& cached, SimTime now) {
  if (!hasUnreportedSite(cached)) return std::nullopt;
  // The same draw as respond(), among the sites this reporter has not filled itself.
  std::vector<const Candidate*> open;
  std::vector<int> configurations;
  for (const Candidate& site : cached.sites) {
    if (reported_.count(site.cell) != 0) continue;
    open.push_back(&site);
    configurations.push_back(site.configuration);
  }
  const Arrival arrival = drawArrival(configurations, rates_, rng_);
  answered_ = std::max(answered_, cached.epoch);
  last_ = PlacementReport{now + fromSeconds(arrival.delay), name_, ++seq_, open[arrival.site]->cell,
                          cached.epoch};
  reported_.insert(last_->cell);
  return last_;
}

ReporterService::ReporterService(GillespieReporter reporter, MessageBus& bus, int lag)
    : reporter_(std::move(reporter)), bus_(&bus), lag_(lag) {
  SWARMBUILD_DEMAND(lag_ >= 0, fmt::format("a reporter lag of {} site sets", lag_));
  bus_->subscribe(channels::kSites, [this](const Delivery& d) {
    if (d.message == nullptr) {
      ++undecodable_;
      return;
    }
    const auto& sites = std::get<SiteSet>(*d.message);
    if (lag_ > 0) {
      remember(sites);
      return;
    }
    if (sites.epoch == reporter_.answeredEpoch()) seenAgain_ = true;
    if (!newest_ || sites.epoch > newest_->epoch) newest_ = sites;
  });
  if (lag_ > 0) {
    bus_->subscribe(channels::kPlacementAck, [this](const Delivery& d) {
      if (d.message == nullptr) return;  // not ours to count: the planner's output
      const auto& ack = std::get<PlacementAck>(*d.message);
      const std::optional<PlacementReport>& last = reporter_.lastReport();
      if (last && ack.reporter == last->reporter && ack.seq == last->seq) acknowledged_ = true;
    });
  }
}

void ReporterService::remember(const SiteSet& sites) {
  if (newest_ && sites.epoch == newest_->epoch) {
    seenAgain_ = true;  // a republication: nothing newer is on its way
    return;
  }
  if (newest_ && sites.epoch < newest_->epoch - lag_) return;  // older than the cache reaches
  cache_.insert_or_assign(sites.epoch, sites);
  if (!newest_ || sites.epoch > newest_->epoch) newest_ = sites;
  while (cache_.begin()->first < newest_->epoch - lag_) cache_.erase(cache_.begin());
}

void ReporterService::publish(const PlacementReport& report) {
  bus_->publish(report);
  ++reports_;
  acknowledged_ = false;
  seenAgain_ = false;
}

bool ReporterService::update() {
  if (!newest_) return false;
  if (newest_->status != PlanStatus::kOk) {
    finalStatus_ = newest_->status;
    return false;
  }
  if (lag_ > 0) return updateLagging();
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

bool ReporterService::updateLagging() {
  const SiteSet& newest = *newest_;
  if (newest.epoch > actedOn_) {
    // A newer set arrived: act on the one `lag_` sets before it (cache_ holds no older one).
    actedOn_ = newest.epoch;
    for (const auto& [epoch, cached] : cache_) {
      if (!reporter_.hasUnreportedSite(cached)) continue;
      if (epoch < newest.epoch) ++stale_;
      publish(*reporter_.respondFrom(cached, newest.utime));
      return true;
    }
    return false;
  }
  if (!seenAgain_) return false;
  seenAgain_ = false;
  if (reporter_.lastReport() && !acknowledged_) {
    bus_->publish(*reporter_.lastReport());  // lost, or not yet handled: the same seq again
    ++resent_;
    return true;
  }
  if (std::optional<PlacementReport> report = reporter_.respondFrom(newest, newest.utime)) {
    publish(*report);
    return true;
  }
  return false;
}

}  // namespace swarmbuild
