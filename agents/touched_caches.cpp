#include "agents/touched_caches.hpp"

#include <algorithm>
#include <utility>

namespace swarmbuild {

std::vector<Cell> TouchedCaches::holders(Cell cell) const {
  std::vector<Cell> out;
  for (int dz = -1; dz <= 1; ++dz) {
    for (int dy = -1; dy <= 1; ++dy) {
      for (int dx = -1; dx <= 1; ++dx) {
        const Cell n{cell.x + dx, cell.y + dy, cell.z + dz};
        if ((n.z == -1 || space_->hasCube(n)) && caches_->isHolder(n)) out.push_back(n);
      }
    }
  }
  return out;
}

std::vector<SiteSighting> TouchedCaches::sightings(Cell cell, SimTime now) const {
  const SimTime lease = caches_->lease();
  // Neighbouring caches mostly hold the same set: read each distinct set once, keeping a site if
  // any cache holding that set is within its radius of it.
  std::vector<std::pair<const SiteSet*, std::vector<Cell>>> read;
  for (const Cell& h : holders(cell)) {
    const SiteSet* s = caches_->freshest(h, now);
    if (!s) continue;
    auto it = std::find_if(read.begin(), read.end(), [s](const auto& p) { return p.first == s; });
    if (it == read.end()) {
      read.emplace_back(s, std::vector<Cell>{h});
    } else {
      it->second.push_back(h);
    }
  }
  std::vector<SiteSighting> out;
  for (const auto& [s, setHolders] : read) {
    for (const Candidate& c : s->sites) {
      if (std::any_of(setHolders.begin(), setHolders.end(),
                      [&](Cell h) { return caches_->inRadius(h, c.cell); })) {
        out.push_back({c.cell, s->utime + lease});
      }
    }
  }
  return out;
}

TouchedCaches::Freshest TouchedCaches::freshest(Cell cell, SimTime now) const {
  Freshest out;
  for (const Cell& h : holders(cell)) {
    const SiteSet* s = caches_->freshest(h, now);
    if (s && (!out.sites || s->epoch > out.sites->epoch)) {
      out.sites = s;
      out.holder = h;
    }
  }
  return out;
}

}  // namespace swarmbuild
