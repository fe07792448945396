#include "agents/structure_caches.hpp"

#include "planner/random.hpp"

#include <algorithm>
#include <utility>

namespace swarmbuild {

void StructureCaches::addHolder(Cell c, SimTime since) {
  if (holders_.emplace(c, Holder{static_cast<uint64_t>(holders_.size()), since}).second) {
    order_.push_back(c);
  }
}

void StructureCaches::publish(SimTime t, SiteSet sites, int64_t& sent, int64_t& lost) {
  auto p = std::make_shared<Publication>();
  p->t = t;
  p->sites = std::move(sites);
  publications_.push_back(p);
  for (const Cell& c : order_) {
    ++sent;
    if (delivery(holders_.at(c), *p).lost) ++lost;
  }
}

const SiteSet* StructureCaches::freshest(Cell c, SimTime now) const {
  const auto it = holders_.find(c);
  if (it == holders_.end()) return nullptr;
  for (auto p = publications_.rbegin(); p != publications_.rend(); ++p) {
    const Publication& pub = **p;
    if (pub.t + lease() <= now) break;    // this and all older ones have expired
    if (pub.t < it->second.since) break;  // published before the cache existed
    const Delivery d = delivery(it->second, pub);
    if (!d.lost && pub.t + d.delay <= now) return &pub.sites;
  }
  return nullptr;
}

bool StructureCaches::holds(const SiteSet& sites, Cell holder, Cell site) const {
  if (!inRadius(holder, site)) return false;
  return std::any_of(sites.sites.begin(), sites.sites.end(),
                     [&](const Candidate& c) { return c.cell == site; });
}

StructureCaches::Delivery StructureCaches::delivery(const Holder& h, const Publication& p) const {
  Rng rng(deriveSeed(deriveSeed(seed_, h.id), static_cast<uint64_t>(p.sites.epoch)));
  const bool lost = rng.uniform01() < config_.loss;
  const double mean = config_.meanDelay;
  return {lost, mean > 0 ? fromSeconds(rng.exponential(1.0 / mean)) : 0};
}

}  // namespace swarmbuild
